// The command line (app/cli.hpp) driven in-process: every flag's validation (one
// line on stderr naming the flag and the value, exit 2, no output file), sequences
// and shards on disk, and pixel history checked against the frame's own buffers.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "app/cli.hpp"
#include "raster/trace.hpp"
#include "scene/frame.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
    int code;
    std::string out, err;
};

Result cli(const std::vector<std::string>& args) {
    std::ostringstream out, err;
    const int code = ts::app::run(args, out, err);
    return {code, out.str(), err.str()};
}

// A fresh, empty scratch directory per test case.
fs::path scratch(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("tileshade_test_cli_" + std::to_string(::getpid())) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::string bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

size_t count(const std::string& text, const std::string& what) {
    size_t n = 0;
    for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
    return n;
}

}  // namespace

TEST_CASE("--help describes every subcommand and flag", "[cli]") {
    const Result top = cli({"--help"});
    CHECK(top.code == 0);
    for (const char* word : {"render", "stages", "trace", "info", "Num5", "Examples"}) CHECK_THAT(top.out, Catch::Contains(word));
    const Result render = cli({"render", "--help"});
    CHECK(render.code == 0);
    for (const char* flag : {"--scene", "--view", "--size", "--tess", "--threads", "--scalar", "--keys", "--camera",
                             "--camera-path", "--frames", "--shard", "--out", "--dump-stages", "--normals"})
        CHECK_THAT(render.out, Catch::Contains(flag));
    const Result trace = cli({"trace", "--help"});
    CHECK_THAT(trace.out, Catch::Contains("--pixel"));
    CHECK_THAT(trace.out, Catch::Contains("--json"));
    CHECK(cli({}).code != 0);  // a subcommand is required
}

TEST_CASE("bad arguments: one line naming the flag and value, exit 2, no file", "[cli][errors]") {
    const fs::path dir = scratch("errors");
    const std::string out = (dir / "x.png").string();
    const fs::path aFile = dir / "file.txt";
    std::ofstream(aFile) << "x";
    struct Case {
        std::vector<std::string> args;
        std::string expected;  // in the message
    };
    const std::vector<Case> cases = {
        {{"render", "--size", "0x10"}, "--size '0x10'"},
        {{"render", "--size", "640"}, "--size '640'"},
        {{"render", "--size", "9000x10"}, "1..8192"},
        {{"render", "--size", "8192x8192"}, "pixels"},
        {{"render", "--tess", "0"}, "--tess '0'"},
        {{"render", "--tess", "65"}, "1..64"},
        {{"render", "--tess", "nan"}, "--tess 'nan'"},
        {{"render", "--tess", "inf"}, "finite"},
        {{"render", "--tess", "abc"}, "not a number"},
        {{"render", "--tess", "16x"}, "not a number"},
        {{"render", "--threads", "-1"}, "--threads '-1'"},
        {{"render", "--threads", "2000"}, "--threads '2000'"},
        {{"render", "--threads", "two"}, "not a whole number"},
        {{"render", "--camera", "1,2,3"}, "--camera '1,2,3'"},
        {{"render", "--camera", "0,1,nan,0,0"}, "finite"},
        {{"render", "--camera", "0,1,2,0,95"}, "pitch"},
        {{"render", "--camera", "1e9,0,0,0,0"}, "1e6"},
        {{"render", "--camera-path", "0,0,0,0,0;1,1,1,1"}, "--camera-path"},
        {{"render", "--camera-path", "0,0,0,0,0"}, "needs --frames"},
        {{"render", "--keys", "W*0"}, "--keys 'W*0'"},
        {{"render", "--keys", "W Jump"}, "'Jump'"},
        {{"render", "--scene", "sphere", "--keys", "W"}, "fixed camera"},
        {{"render", "--out", (dir / "missing" / "x.png").string()}, "does not exist"},
        {{"render", "--out", (dir / "x.jpg").string()}, ".png or .exr"},
        {{"render", "--out", dir.string() + "/"}, "--out"},
        {{"render", "--model", (dir / "missing.obj").string()}, "no such file"},
        {{"render", "--floor-normal", dir.string()}, "not a regular file"},
        {{"render", "--frames", "0"}, "--frames '0'"},
        {{"render", "--frames", "many"}, "--frames 'many'"},
        {{"render", "--shard", "3/2", "--frames", "4"}, "--shard '3/2'"},
        {{"render", "--shard", "0/2"}, "needs --frames"},
        {{"render", "--shard", "1-2", "--frames", "4"}, "I/N"},
        {{"render", "--scene", "castle"}, "--scene"},
        {{"render", "--bogus"}, "--bogus"},
        {{"render", "--out", out, "--tess"}, "--tess"},  // a flag without its value
        {{"trace", "--size", "64x36"}, "--pixel"},
        {{"trace", "--size", "64x36", "--pixel", "64,0"}, "outside the 64x36 image"},
        {{"trace", "--size", "64x36", "--pixel", "-1,3"}, "--pixel '-1,3'"},
        {{"trace", "--size", "64x36", "--pixel", "a,b"}, "X,Y"},
        {{"stages", "--dir", aFile.string()}, "not a directory"},
        {{"stages", "--dir", (dir / "no" / "such" / "dir").string()}, "cannot be created"},
        {{"stages", "--scene", "bunny", "--dir", (dir / "s").string()}, "--scene 'bunny'"},
    };
    for (const Case& c : cases) {
        std::vector<std::string> args = c.args;
        if (args[0] == "render" && std::find(args.begin(), args.end(), "--out") == args.end()) {
            args.push_back("--out");
            args.push_back(out);
        }
        std::string line;
        for (const auto& a : args) line += a + " ";
        INFO(line);
        const Result r = cli(args);
        CHECK(r.code == 2);
        CHECK(r.out.empty());
        CHECK_THAT(r.err, Catch::StartsWith("tileshade: ") && Catch::Contains(c.expected));
        CHECK(count(r.err, "\n") == 1);
    }
    // Nothing was written by any of them.
    std::vector<fs::path> left;
    for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path());
    CHECK(left == std::vector<fs::path>{aFile});
}

TEST_CASE("render keeps the README's first command and writes only complete files", "[cli]") {
    const fs::path dir = scratch("render");
    const Result r = cli({"render", "--scene", "bunny", "--size", "64x36", "--out", (dir / "bunny.png").string()});
    REQUIRE(r.code == 0);
    CHECK(r.err.empty());
    CHECK_THAT(r.out, Catch::Contains("bunny.png: 64x36, scene bunny"));
    // The pass's line carries its measured time, as the main frame's passes do.
    const size_t pass = r.out.find("\n  bunny ");
    REQUIRE(pass != std::string::npos);
    CHECK(std::stod(r.out.substr(pass + 8)) > 0.0);
    CHECK(fs::file_size(dir / "bunny.png") > 0);
    // Only the image: the temporary name was renamed away.
    CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
    const Result info = cli({"info"});
    CHECK(info.code == 0);
    for (const char* word : {"build", "float lanes", "tiles: 64x64", "threads", "live viewer"})
        CHECK_THAT(info.out, Catch::Contains(word));
}

TEST_CASE("a key script sequence: frame k is the state after k+1 key frames, and shards split it", "[cli][sequence]") {
    const fs::path dir = scratch("sequence");
    const std::vector<std::string> frame = {"--scene", "bunny", "--size", "48x32", "--threads", "2"};
    auto with = [&](std::vector<std::string> args) {
        args.insert(args.begin() + 1, frame.begin(), frame.end());
        return cli(args);
    };
    REQUIRE(with({"render", "--keys", "Right*10 D*4", "--out", (dir / "still.png").string()}).code == 0);
    const Result seq = with({"render", "--keys", "Right*10 D*4", "--frames", "14", "--out", (dir / "f.png").string()});
    REQUIRE(seq.code == 0);
    CHECK_THAT(seq.err, Catch::Contains("14/14 frames") && Catch::Contains("left"));
    for (int k = 0; k < 14; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "f_%04d.png", k);
        CHECK(fs::exists(dir / name));
    }
    CHECK(bytes(dir / "f_0013.png") == bytes(dir / "still.png"));
    CHECK(bytes(dir / "f_0000.png") != bytes(dir / "f_0013.png"));

    const fs::path shardDir = dir / "shard";
    fs::create_directory(shardDir);
    const Result shard = with({"render", "--keys", "Right*10 D*4", "--frames", "14", "--shard", "1/4", "--out",
                               (shardDir / "f.png").string()});
    REQUIRE(shard.code == 0);
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(shardDir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    CHECK(names == std::vector<std::string>{"f_0001.png", "f_0005.png", "f_0009.png", "f_0013.png"});
    for (const auto& n : names) CHECK(bytes(shardDir / n) == bytes(dir / n));  // a shard renders the same frames

    // A camera path through two poses, five frames.
    const Result path = with({"render", "--camera-path", "0,0.5,3.2,-20,0;0,0.5,3.2,20,0", "--frames", "5", "--out",
                              (dir / "p.png").string()});
    REQUIRE(path.code == 0);
    CHECK(fs::exists(dir / "p_0004.png"));
}

TEST_CASE("stages writes every buffer as PNG and EXR", "[cli]") {
    const fs::path dir = scratch("stages") / "buffers";
    const Result r = cli({"stages", "--size", "64x36", "--dir", dir.string()});
    REQUIRE(r.code == 0);
    for (const char* name : {"shadow_map_1", "scene_with_light_and_shadow", "magic_sphere_normals", "blurred_blend",
                             "final_image", "view"}) {
        CHECK(fs::exists(dir / (std::string(name) + ".png")));
        CHECK(fs::exists(dir / (std::string(name) + ".exr")));
    }
}

TEST_CASE("pixel history agrees with the buffers the frame wrote", "[cli][trace]") {
    ts::MainFrame frame;
    ts::FrameSettings settings;
    settings.width = 64, settings.height = 36;
    ts::Pipeline pipeline;
    ts::PixelTrace trace;
    trace.x = 30, trace.y = 20;  // on the bunny, in front of the floor
    pipeline.setTrace(&trace);
    frame.render(pipeline, settings);

    const std::string lit = "scene with light and shadow";
    std::vector<const ts::FragmentRecord*> litFragments;
    for (const auto& f : trace.fragments)
        if (f.pass == lit) litFragments.push_back(&f);
    REQUIRE(litFragments.size() >= 2);  // the floor and the bunny both cover it

    const ts::FragmentRecord* lastPassed = nullptr;
    for (size_t i = 0; i < litFragments.size(); ++i) {
        const ts::FragmentRecord& f = *litFragments[i];
        INFO("fragment " << i << " primitive " << f.primitiveId);
        REQUIRE(f.inputs.size() >= 4);
        CHECK(f.inputs[0] == 30.5f);  // svPosition: the pixel centre, D3D11's SV_Position
        CHECK(f.inputs[1] == 20.5f);
        CHECK(f.inputs[2] == f.depth);
        // Less-than depth test against what the buffer held; a failed fragment leaves the pixel.
        CHECK(f.depthPassed == (f.depth < f.storedDepth));
        if (!f.depthPassed) CHECK(f.after == f.before);
        if (f.depthPassed) {
            CHECK(f.after == f.output);  // opaque, all channels written
            lastPassed = &f;
        }
        // Fragments of one pass chain: each starts from what the one before left.
        if (i == 0) CHECK(f.before == ts::Rgba{0.0f, 0.0f, 0.0f, 1.0f});  // the pass's clear colour
        else CHECK(f.before == litFragments[i - 1]->after);
    }
    REQUIRE(lastPassed);
    CHECK(lastPassed->output == frame.litScene.at(30, 20));

    // The CLI prints the same history: one record per fragment, as text and as JSON.
    const std::vector<std::string> args = {"trace", "--size", "64x36", "--pixel", "30,20"};
    const Result text = cli(args);
    REQUIRE(text.code == 0);
    CHECK(count(text.out, "  primitive ") == trace.fragments.size());
    CHECK_THAT(text.out, Catch::Contains("pass '" + lit + "'"));
    std::vector<std::string> jsonArgs = args;
    jsonArgs.push_back("--json");
    const Result json = cli(jsonArgs);
    REQUIRE(json.code == 0);
    CHECK_THAT(json.out, Catch::StartsWith("{\"pixel\":[30,20]") && Catch::EndsWith("}\n"));
    CHECK(count(json.out, "\"pass\":") == trace.fragments.size());
    CHECK(count(json.out, "{") == count(json.out, "}"));
    CHECK(count(json.out, "[") == count(json.out, "]"));
}
