// Bad input, one test case per class: every file the tests feed in is generated here
// (in a fresh temporary directory), and each must end in one ts::InputError whose
// message is a single line naming the input, with no output file created and an
// existing one left with its old bytes. What a valid but unusual input must still do
// (a 300-corner polygon, a UTF-8 byte order mark, CRLF lines) is checked alongside.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "raster/target.hpp"
#include "scene/errors.hpp"
#include "scene/image_io.hpp"
#include "scene/mesh.hpp"

using namespace ts;
namespace fs = std::filesystem;

namespace {

using Bytes = std::vector<unsigned char>;

// A directory of its own per test case (ctest may run cases in parallel), removed
// with everything in it at the end.
struct ScratchDir {
    fs::path path;
    ScratchDir() {
        static int counter = 0;
        path = fs::temp_directory_path() /
               ("tileshade_badinput_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~ScratchDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;

    fs::path write(const std::string& name, const std::string& text) const {
        const fs::path p = path / name;
        std::ofstream(p, std::ios::binary) << text;
        return p;
    }
    fs::path write(const std::string& name, const Bytes& bytes) const {
        return write(name, std::string(bytes.begin(), bytes.end()));
    }
    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(path)) names.push_back(e.path().filename().string());
        return names;
    }
};

Bytes readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Runs f, which must throw InputError; returns its message after checking the
// contract: one line, naming `input`.
std::string inputError(const std::function<void()>& f, const std::string& input) {
    std::string message;
    bool threw = false;
    try {
        f();
    } catch (const InputError& e) {
        threw = true;
        message = e.what();
    }
    INFO("input: " << input);
    REQUIRE(threw);
    INFO("message: " << message);
    CHECK(message.find(input) != std::string::npos);
    CHECK(message.find('\n') == std::string::npos);
    CHECK(message.find('\r') == std::string::npos);
    return message;
}

std::string objError(const fs::path& p) {
    return inputError([&] { loadObj(p); }, p.string());
}

// Three vertices of a unit right triangle, then whatever the case adds.
const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

// A regular n-gon in the xy plane as one face (counter-clockwise).
std::string polygonObj(int n) {
    std::ostringstream s;
    s.precision(9);
    for (int i = 0; i < n; ++i) {
        const double a = 2.0 * M_PI * i / n;
        s << "v " << std::cos(a) << " " << std::sin(a) << " 0\n";
    }
    s << "f";
    for (int i = 1; i <= n; ++i) s << " " << i;
    s << "\n";
    return s.str();
}

// A small valid grid mesh with normals and uvs: the source of truncated files.
std::string gridObj(int n) {
    std::ostringstream s;
    for (int y = 0; y <= n; ++y)
        for (int x = 0; x <= n; ++x) s << "v " << x * 0.25 << " " << y * 0.25 << " 0.5\n";
    s << "vn 0 0 1\nvt 0.5 0.5\n";
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const int a = y * (n + 1) + x + 1, b = a + 1, c = a + n + 2, d = a + n + 1;
            s << "f " << a << "/1/1 " << b << "/1/1 " << c << "/1/1\nf " << a << "/1/1 " << c << "/1/1 " << d
              << "/1/1\n";
        }
    return s.str();
}

// ---- crafted image bytes ----------------------------------------------------------

uint32_t crc32(const unsigned char* p, size_t n) {
    uint32_t c = 0xffffffffu;
    for (size_t i = 0; i < n; ++i) {
        c ^= p[i];
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return c ^ 0xffffffffu;
}

void putBe32(Bytes& b, uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<unsigned char>(v >> s));
}

void appendPngChunk(Bytes& png, const char* type, const Bytes& data) {
    Bytes chunk(type, type + 4);
    chunk.insert(chunk.end(), data.begin(), data.end());
    putBe32(png, static_cast<uint32_t>(data.size()));
    png.insert(png.end(), chunk.begin(), chunk.end());
    putBe32(png, crc32(chunk.data(), chunk.size()));
}

// A PNG signature, an IHDR chunk, the given IDAT chunks and an IEND, every CRC valid.
// With no IDAT, enough for a header reader.
Bytes pngFile(uint32_t w, uint32_t h, unsigned char bitDepth, unsigned char colourType,
              const std::vector<Bytes>& idats = {}) {
    Bytes b = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
    Bytes header;
    putBe32(header, w);
    putBe32(header, h);
    header.insert(header.end(), {bitDepth, colourType, 0, 0, 0});
    appendPngChunk(b, "IHDR", header);
    for (const Bytes& idat : idats) appendPngChunk(b, "IDAT", idat);
    appendPngChunk(b, "IEND", {});
    return b;
}

Bytes pngHeader(uint32_t w, uint32_t h, unsigned char bitDepth, unsigned char colourType) {
    return pngFile(w, h, bitDepth, colourType);
}

// A zlib stream holding `raw` in one stored (uncompressed) deflate block, so the test
// needs no compressor: RFC 1950 header, RFC 1951 block header, data, Adler-32.
Bytes zlibStored(const Bytes& raw) {
    Bytes z = {0x78, 0x01, 0x01};
    const auto n = static_cast<uint16_t>(raw.size());
    z.insert(z.end(), {static_cast<unsigned char>(n), static_cast<unsigned char>(n >> 8),
                       static_cast<unsigned char>(~n), static_cast<unsigned char>(~n >> 8)});
    z.insert(z.end(), raw.begin(), raw.end());
    uint32_t a = 1, b = 0;
    for (unsigned char c : raw) {
        a = (a + c) % 65521u;
        b = (b + a) % 65521u;
    }
    putBe32(z, (b << 16) | a);
    return z;
}

ColorTarget gradient(int w, int h) {
    ColorTarget t(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) t.at(x, y) = {float(x) / float(w), float(y) / float(h), 0.25f, 1.0f};
    return t;
}

// Offset of the value of the OpenEXR header attribute `name` of `type` (after its
// 4-byte size), or 0 when absent.
size_t exrAttribute(const Bytes& b, const std::string& name, const std::string& type) {
    std::string key = name;
    key.push_back('\0');
    key += type;
    key.push_back('\0');
    const std::string s(b.begin(), b.end());
    const size_t at = s.find(key);
    return at == std::string::npos ? 0 : at + key.size() + 4;
}

void putLe32(Bytes& b, size_t at, int32_t v) {
    for (int k = 0; k < 4; ++k) b[at + size_t(k)] = static_cast<unsigned char>(uint32_t(v) >> (8 * k));
}

const std::array<std::function<Texture2D(const fs::path&)>, 2> kLoaders = {
    [](const fs::path& p) { return loadImageRgba8(p); }, [](const fs::path& p) { return loadImageFloat(p); }};

std::string imageError(const fs::path& p) {
    std::string first;
    for (const auto& load : kLoaders) {
        const std::string m = inputError([&] { load(p); }, p.string());
        if (first.empty()) first = m;
    }
    return first;
}

}  // namespace

// ---- OBJ files ------------------------------------------------------------------------

TEST_CASE("bad OBJ: a missing file or a directory or an empty file", "[badinput][mesh]") {
    ScratchDir dir;
    CHECK_THAT(objError(dir.path / "missing.obj"), Catch::Contains("not found"));
    CHECK_THAT(objError(dir.path), Catch::Contains("not a regular file"));
    CHECK_THAT(objError(dir.write("empty.obj", "")), Catch::Contains("empty"));
    CHECK_THAT(objError(dir.write("blank.obj", "\n\n  \t\n# only a comment\n")), Catch::Contains("no triangles"));
}

TEST_CASE("bad OBJ: truncated at every byte never crashes and mid-face or mid-number cuts are errors",
          "[badinput][mesh]") {
    ScratchDir dir;
    const std::string full = gridObj(3);
    REQUIRE(loadObj(dir.write("full.obj", full)).triangleCount() == 18);
    int loaded = 0, refused = 0;
    for (size_t cut = 0; cut < full.size(); ++cut) {
        const fs::path p = dir.write("cut.obj", full.substr(0, cut));
        try {
            const Mesh m = loadObj(p);
            CHECK(m.triangleCount() <= 18);
            ++loaded;
        } catch (const InputError& e) {
            const std::string m = e.what();
            CHECK(m.find(p.string()) != std::string::npos);
            CHECK(m.find('\n') == std::string::npos);
            ++refused;
        }
    }
    // A cut at the end of a line or of a complete number leaves a valid, smaller file.
    CHECK(loaded > 0);
    CHECK(refused > 0);
    const size_t lastFace = full.rfind("\nf ");
    const std::string midFace = full.substr(0, full.find(' ', full.find(' ', lastFace + 3) + 1));  // "f a b"
    CHECK_THAT(objError(dir.write("midface.obj", midFace)), Catch::Contains("at least 3 vertices"));
    CHECK_THAT(objError(dir.write("midnumber.obj", "v 0 0 0\nv 1 0 0\nv 0 1.5e")), Catch::Contains("not a number"));
    CHECK_THAT(objError(dir.write("midvertex.obj", kTriangle + "v 0.5 0.5\nf 1 2 3\n")),
               Catch::Contains("line 4") && Catch::Contains("3 coordinates"));
}

TEST_CASE("bad OBJ: binary garbage", "[badinput][mesh]") {
    ScratchDir dir;
    std::mt19937 rng(20240611);
    for (int round = 0; round < 40; ++round) {
        std::string bytes(1 + rng() % 4096, '\0');
        // Half the files have no NUL byte, so they reach the parser itself.
        const unsigned lowest = round % 2 ? 1u : 0u;
        for (char& c : bytes) c = static_cast<char>(lowest + rng() % (256u - lowest));
        objError(dir.write("garbage.obj", bytes));
    }
    CHECK_THAT(objError(dir.write("elf.obj", std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10))),
               Catch::Contains("NUL"));
}

TEST_CASE("bad OBJ: UTF-16 text with and without a byte order mark", "[badinput][mesh]") {
    ScratchDir dir;
    const std::string text = kTriangle + "f 1 2 3\n";
    std::string le = "\xff\xfe", be = "\xfe\xff", bare;
    for (char c : text) {
        le += c;
        le += '\0';
        be += '\0';
        be += c;
        bare += c;
        bare += '\0';
    }
    CHECK_THAT(objError(dir.write("utf16le.obj", le)), Catch::Contains("UTF-16"));
    CHECK_THAT(objError(dir.write("utf16be.obj", be)), Catch::Contains("UTF-16"));
    CHECK_THAT(objError(dir.write("utf16bare.obj", bare)), Catch::Contains("UTF-16"));
    // UTF-8 with a byte order mark and CRLF line ends is fine.
    std::string crlf = "\xef\xbb\xbf";
    for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    CHECK(loadObj(dir.write("utf8bom.obj", crlf)).triangleCount() == 1);
}

TEST_CASE("bad OBJ: indices out of range or zero or negative beyond the vertex count", "[badinput][mesh]") {
    ScratchDir dir;
    CHECK_THAT(objError(dir.write("past.obj", kTriangle + "f 1 2 4\n")), Catch::Contains("out of range"));
    CHECK_THAT(objError(dir.write("negative.obj", kTriangle + "f -1 -2 -4\n")), Catch::Contains("out of range"));
    CHECK_THAT(objError(dir.write("negbig.obj", kTriangle + "f -1 -2 -2147483648\n")), Catch::Contains("out of range"));
    CHECK_THAT(objError(dir.write("zero.obj", kTriangle + "f 0 1 2\n")), Catch::Contains("line 4"));
    // tinyobjloader drops a quad with a bad index with only a warning; a polygon keeps it.
    CHECK_THAT(objError(dir.write("quad.obj", kTriangle + "v 1 1 0\nf 1 2 4 9\n")), Catch::Contains("out of range"));
    CHECK_THAT(objError(dir.write("pentagon.obj", kTriangle + "v 1 1 0\nv 2 2 0\nf 1 2 -9 4 5\n")),
               Catch::Contains("out of range"));
    CHECK_THAT(objError(dir.write("normal.obj", kTriangle + "vn 0 0 1\nf 1//1 2//1 3//7\n")),
               Catch::Contains("out of range") || Catch::Contains("line"));
    // Relative indices that stay in range are valid OBJ.
    CHECK(loadObj(dir.write("relative.obj", kTriangle + "f -3 -2 -1\n")).triangleCount() == 1);
}

TEST_CASE("bad OBJ: NaN and Inf and out-of-float-range coordinates", "[badinput][mesh]") {
    ScratchDir dir;
    const char* lines[] = {"v nan 0 0",  "v 0 inf 0",       "v 0 0 -Infinity", "v 1e39 0 0", "v 0 -NaN 0",
                           "vn nan 0 1", "vt inf 0",        "v 0 0 0 nan",     "v 0x 0 0",   "v 0 0 abc"};
    int i = 0;
    for (const char* line : lines) {
        const std::string m = objError(dir.write("nan" + std::to_string(i++) + ".obj",
                                                 kTriangle + line + "\nf 1 2 3\n"));
        CHECK_THAT(m, Catch::Contains("line 4"));
        CHECK_THAT(m, Catch::Contains("non-finite") || Catch::Contains("not a number"));
    }
    // A denormal or underflowing coordinate is a finite number.
    CHECK(loadObj(dir.write("tiny.obj", "v 1e-40 0 0\nv 1 1e-50 0\nv 0 1 0\nf 1 2 3\n")).triangleCount() == 1);
}

TEST_CASE("bad OBJ: a header claiming a billion faces and indices near 2^31 and 2^32", "[badinput][mesh]") {
    ScratchDir dir;
    // OBJ has no counts; what a hostile header can do is name huge indices. None may
    // allocate by them or wrap around into range.
    const std::string header = "# Exported by a hostile tool\n# faces 1000000000\n# vertices 3000000000\n";
    CHECK_THAT(objError(dir.write("billion.obj", header + kTriangle + "f 1 2 1000000000\n")),
               Catch::Contains("out of range"));
    CHECK_THAT(objError(dir.write("int31.obj", header + kTriangle + "f 1 2 2147483647\n")),
               Catch::Contains("out of range"));
    CHECK_THAT(objError(dir.write("int32.obj", header + kTriangle + "f 1 2 4294967298\n")),
               Catch::Contains("out of range") || Catch::Contains("line"));
    CHECK_THAT(objError(dir.write("int64.obj", header + kTriangle + "f 1 2 99999999999999999999\n")),
               Catch::Contains("out of range") || Catch::Contains("line"));
}

TEST_CASE("bad OBJ: faces with 2 corners are refused and 300 corners triangulate but self-intersecting and huge polygons are refused",
          "[badinput][mesh]") {
    ScratchDir dir;
    CHECK_THAT(objError(dir.write("two.obj", kTriangle + "f 1 2\n")), Catch::Contains("at least 3 vertices"));
    CHECK_THAT(objError(dir.write("twomixed.obj", kTriangle + "f 1 2 3\nf 2 3\n")),
               Catch::Contains("line 5") && Catch::Contains("has 2"));
    CHECK_THAT(objError(dir.write("one.obj", kTriangle + "f 1\n")), Catch::Contains("has 1"));

    // 300 corners: valid OBJ, a convex polygon gives n - 2 triangles covering its area.
    const Mesh m = loadObj(dir.write("convex300.obj", polygonObj(300)));
    CHECK(m.triangleCount() == 298);
    double area = 0.0;
    for (size_t t = 0; t < m.triangleCount(); ++t) {
        const glm::dvec3 a(m.vertices[m.indices[3 * t]].position), b(m.vertices[m.indices[3 * t + 1]].position),
            c(m.vertices[m.indices[3 * t + 2]].position);
        area += 0.5 * glm::length(glm::cross(b - a, c - a));
    }
    CHECK(area == Approx(0.5 * 300 * std::sin(2.0 * M_PI / 300)).epsilon(1e-5));

    // A self-intersecting 300-corner star: tinyobjloader's ear clipping gives up on it.
    std::ostringstream star;
    for (int i = 0; i < 300; ++i) {
        const double r = i % 2 ? 1.0 : 0.2, a = 2.0 * M_PI * double((i * 137) % 300) / 300.0;
        star << "v " << r * std::cos(a) << " " << r * std::sin(a) << " 0\n";
    }
    star << "f";
    for (int i = 1; i <= 300; ++i) star << " " << i;
    star << "\n";
    CHECK_THAT(objError(dir.write("star300.obj", star.str())), Catch::Contains("triangulated"));

    // Triangulation is quadratic in the corners: a 100,000-corner face is refused up front.
    CHECK_THAT(objError(dir.write("huge.obj", polygonObj(100000))), Catch::Contains("100000 vertices"));
}

// ---- images ---------------------------------------------------------------------------

TEST_CASE("bad image: missing or a directory or empty or not an image", "[badinput][io]") {
    ScratchDir dir;
    CHECK_THAT(imageError(dir.path / "missing.png"), Catch::Contains("no such file"));
    fs::create_directory(dir.path / "folder.png");
    CHECK_THAT(imageError(dir.path / "folder.png"), Catch::Contains("directory"));
    CHECK_THAT(imageError(dir.write("empty.png", "")), Catch::Contains("empty"));
    CHECK_THAT(imageError(dir.write("text.png", "this is not an image\n")), Catch::Contains("not a decodable image"));
    std::mt19937 rng(7);
    for (int round = 0; round < 20; ++round) {
        Bytes junk(1 + rng() % 2048);
        for (auto& c : junk) c = static_cast<unsigned char>(rng());
        imageError(dir.write("junk.bin", junk));
    }
}

TEST_CASE("bad image: truncated PNG and EXR and HDR files at many lengths", "[badinput][io]") {
    ScratchDir dir;
    const ColorTarget src = gradient(37, 23);
    writePng(dir.path / "full.png", src);
    writeExr(dir.path / "full.exr", src);
    std::ostringstream hdr;
    hdr << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 16 +X 16\n";
    for (int i = 0; i < 16 * 16; ++i) hdr << char(128) << char(64) << char(32) << char(129);
    dir.write("full.hdr", hdr.str());
    for (const char* name : {"full.png", "full.exr", "full.hdr"}) {
        const Bytes full = readBytes(dir.path / name);
        REQUIRE(full.size() > 64);
        const Texture2D whole = loadImageFloat(dir.path / name);
        // Cut inside the header, inside the pixel data, and one byte short. A cut that
        // loses only a trailer (a PNG's end chunk) may still load, but then exactly the
        // whole image: never a partial one.
        for (size_t cut : {size_t(3), size_t(16), size_t(40), full.size() / 3, full.size() / 2, full.size() - 1}) {
            const fs::path p = dir.write(std::string("cut_") + std::to_string(cut) + "_" + name,
                                         Bytes(full.begin(), full.begin() + long(cut)));
            Texture2D t;
            try {
                t = loadImageFloat(p);
            } catch (const InputError& e) {
                CHECK(std::string(e.what()).find(p.string()) != std::string::npos);
                continue;
            }
            INFO(p.string() << " loaded although truncated");
            REQUIRE(t.width() == whole.width());
            REQUIRE(t.height() == whole.height());
            CHECK(std::memcmp(t.floatTexels(), whole.floatTexels(), sizeof(Rgba) * size_t(t.width() * t.height())) == 0);
        }
    }
}

TEST_CASE("bad image: zero and absurd dimensions in the header", "[badinput][io]") {
    ScratchDir dir;
    imageError(dir.write("zero_w.png", pngHeader(0, 16, 8, 6)));
    imageError(dir.write("zero_h.png", pngHeader(16, 0, 8, 6)));
    CHECK_THAT(imageError(dir.write("huge.png", pngHeader(100000, 100000, 8, 6))), Catch::Contains("absurd"));
    CHECK_THAT(imageError(dir.write("wide.png", pngHeader(uint32_t(kMaxImageExtent) + 1, 1, 8, 2))),
               Catch::Contains("absurd"));
    imageError(dir.write("int_max.png", pngHeader(0x7fffffffu, 0x7fffffffu, 8, 6)));
    imageError(dir.write("uint_max.png", pngHeader(0xffffffffu, 1, 8, 6)));
    imageError(dir.write("zero.ppm", "P6\n0 0\n255\n"));
    CHECK_THAT(imageError(dir.write("huge.ppm", "P6\n100000 100000\n255\n\x01\x02\x03")), Catch::Contains("absurd"));
    imageError(dir.write("billion.ppm", "P6\n1000000000 1000000000\n255\n\x01\x02\x03"));

    // OpenEXR: the data window, patched in a file tinyexr wrote.
    writeExr(dir.path / "good.exr", gradient(8, 8));
    const Bytes good = readBytes(dir.path / "good.exr");
    const size_t window = exrAttribute(good, "dataWindow", "box2i");
    REQUIRE(window != 0);
    struct Box {
        int32_t x0, y0, x1, y1;
        const char* name;
    };
    const Box boxes[] = {{0, 0, 1000000000, 7, "exr_wide.exr"},
                         {0, 0, 7, -1, "exr_empty.exr"},
                         {-2147483647 - 1, 0, 2147483647, 7, "exr_intrange.exr"},
                         {5, 5, 0, 0, "exr_inverted.exr"}};
    for (const Box& box : boxes) {
        Bytes b = good;
        putLe32(b, window, box.x0);
        putLe32(b, window + 4, box.y0);
        putLe32(b, window + 8, box.x1);
        putLe32(b, window + 12, box.y1);
        imageError(dir.write(box.name, b));
    }
}

TEST_CASE("bad image: impossible channel layouts and bit depths", "[badinput][io]") {
    ScratchDir dir;
    // PNG colour type 5 does not exist; RGB at 1 bit and palette at 16 bits are not allowed.
    imageError(dir.write("ctype5.png", pngHeader(4, 4, 8, 5)));
    imageError(dir.write("rgb1bit.png", pngHeader(4, 4, 1, 2)));
    imageError(dir.write("palette16.png", pngHeader(4, 4, 16, 3)));
    imageError(dir.write("depth7.png", pngHeader(4, 4, 7, 0)));
    // PNM: a maximum value past 16 bits; PAM (P7), which declares its own depth.
    imageError(dir.write("maxval.pgm", "P5\n2 2\n70000\n\x01\x02\x03\x04\x05\x06\x07\x08"));
    imageError(dir.write("pam.pam", "P7\nWIDTH 2\nHEIGHT 2\nDEPTH 9\nMAXVAL 255\nTUPLTYPE X\nENDHDR\n"));

    // OpenEXR without R, G and B channels: rename R in a file tinyexr wrote.
    writeExr(dir.path / "good.exr", gradient(8, 8));
    Bytes b = readBytes(dir.path / "good.exr");
    size_t at = exrAttribute(b, "channels", "chlist");
    REQUIRE(at != 0);
    bool renamed = false;
    while (at < b.size() && b[at] != 0) {
        const size_t nameLength = std::strlen(reinterpret_cast<const char*>(&b[at]));
        if (nameLength == 1 && b[at] == 'R') {
            b[at] = 'X';
            renamed = true;
        }
        at += nameLength + 1 + 16;  // name, pixel type, pLinear + reserved, x and y sampling
    }
    REQUIRE(renamed);
    CHECK_THAT(imageError(dir.write("no_red.exr", b)), Catch::Contains("R, G and B"));
}

TEST_CASE("bad image: PNM and TGA and BMP files that stb_image 2.27 reads past their end and 16-bit PNM", "[badinput][io]") {
    ScratchDir dir;
    // A TGA header (found by fuzz_image) claiming 3083 x 3597 pixels of 15 bits, with
    // a 126-byte id field, in 17 bytes: stb_image returns 11 million black pixels.
    CHECK_THAT(imageError(dir.write("header.tga", std::string("\x7e\0\x02\0\0\0\x02\0\0\x24\0\0\x0b\x0c\x0d\x0e\x0f", 17))),
               Catch::Contains("truncated"));
    // A 24-bit BMP of 64 x 64 cut after its headers.
    Bytes bmp = {'B', 'M', 0x36, 0x30, 0, 0, 0, 0, 0, 0, 54, 0, 0, 0, 40, 0, 0, 0, 64, 0, 0, 0, 64, 0, 0, 0, 1, 0, 24, 0};
    bmp.resize(54, 0);
    CHECK_THAT(imageError(dir.write("headers.bmp", bmp)), Catch::Contains("truncated"));
    // Header for 2x2 RGB, 3 of its 12 pixel bytes: stb_image would return the other 9
    // uninitialised. Also cut inside a comment and right after the header.
    CHECK_THAT(imageError(dir.write("short.ppm", std::string("P6\n2 2\n255\n\x01\x02\x03"))),
               Catch::Contains("truncated"));
    CHECK_THAT(imageError(dir.write("bare.pgm", std::string("P5 # a comment\n3 1 255\n"))),
               Catch::Contains("truncated"));
    imageError(dir.write("short16.pgm", std::string("P5\n2 2\n65535\n\x01\x02\x03\x04\x05")));

    // A complete 16-bit grey PGM (big-endian samples 0x0102, 0xff00) decodes exactly:
    // stb_image itself overran its buffer converting this to RGBA.
    const fs::path grey16 = dir.write("grey16.pgm", std::string("P5\n2 1\n65535\n\x01\x02\xff\x00", 17));
    const Texture2D f = loadImageFloat(grey16);
    REQUIRE(f.width() == 2);
    CHECK(f.fetch(0, 0).r == 258.0f / 65535.0f);
    CHECK(f.fetch(0, 0).g == f.fetch(0, 0).r);
    CHECK(f.fetch(1, 0).b == 65280.0f / 65535.0f);
    CHECK(f.fetch(1, 0).a == 1.0f);
    const Texture2D b = loadImageRgba8(grey16);
    REQUIRE(b.width() == 2);
    CHECK(b.rgba8Texels()[0] == 1);  // 0x0102 >> 8
    CHECK(b.rgba8Texels()[4] == 0xff);
    CHECK(b.rgba8Texels()[7] == 255);
    // And a 16-bit RGB PPM.
    const fs::path rgb16 = dir.write("rgb16.ppm", std::string("P6 1 1 65535\n\x10\x00\x20\x00\x30\x00", 19));
    const Texture2D c = loadImageFloat(rgb16);
    CHECK(c.fetch(0, 0).r == 4096.0f / 65535.0f);
    CHECK(c.fetch(0, 0).b == 12288.0f / 65535.0f);
    CHECK(c.fetch(0, 0).a == 1.0f);
}

TEST_CASE("a PNG whose first IDAT chunk is empty loads exactly", "[badinput][io]") {
    // Legal PNG (an IDAT may hold zero bytes). fuzz_image found that stb_image 2.27
    // hands memcpy a null destination for it (zero bytes, so harmless, but UBSan's
    // nonnull check fires); tests/fuzz/CMakeLists.txt says why that check is off
    // for stb_image's code only. This checks the file still decodes to its texels.
    ScratchDir dir;
    const Bytes scanline = {0, 10, 20, 30, 255, 200, 150, 100, 50};  // filter none, 2 RGBA pixels
    const fs::path png = dir.write("empty_idat.png", pngFile(2, 1, 8, 6, {{}, zlibStored(scanline)}));
    const Texture2D t = loadImageRgba8(png);
    REQUIRE(t.width() == 2);
    REQUIRE(t.height() == 1);
    const Bytes expected(scanline.begin() + 1, scanline.end());
    CHECK(Bytes(t.rgba8Texels(), t.rgba8Texels() + expected.size()) == expected);
    const Texture2D f = loadImageFloat(png);
    CHECK(f.fetch(1, 0).r == 200.0f / 255.0f);
    CHECK(f.fetch(1, 0).a == 50.0f / 255.0f);
}

// ---- output paths ---------------------------------------------------------------------

namespace {

using Writer = std::function<void(const fs::path&, const ColorTarget&)>;
const std::array<std::pair<const char*, Writer>, 2> kWriters = {
    std::pair<const char*, Writer>{"png", [](const fs::path& p, const ColorTarget& t) { writePng(p, t); }},
    std::pair<const char*, Writer>{"exr", [](const fs::path& p, const ColorTarget& t) { writeExr(p, t); }}};

std::string writeError(const Writer& write, const fs::path& p, const ColorTarget& image) {
    return inputError([&] { write(p, image); }, p.string());
}

}  // namespace

TEST_CASE("unwritable output: a missing directory or a directory or a file as the directory", "[badinput][io]") {
    ScratchDir dir;
    const ColorTarget image = gradient(16, 16);
    for (const auto& [ext, write] : kWriters) {
        const std::string name = std::string("out.") + ext;
        CHECK_THAT(writeError(write, dir.path / "missing" / name, image), Catch::Contains("does not exist"));
        CHECK_FALSE(fs::exists(dir.path / "missing"));
        fs::create_directory(dir.path / name);
        CHECK_THAT(writeError(write, dir.path / name, image), Catch::Contains("is a directory"));
        CHECK(fs::is_directory(dir.path / name));
        CHECK(fs::is_empty(dir.path / name));
        fs::remove(dir.path / name);
        const fs::path file = dir.write("plain.txt", "a file, not a directory");
        CHECK_THAT(writeError(write, file / name, image), Catch::Contains("not a directory"));
        CHECK(readBytes(file).size() == 23);
        CHECK_THAT(writeError(write, dir.path / "", image), Catch::Contains("no file name"));
    }
    CHECK(dir.entries() == std::vector<std::string>{"plain.txt"});
}

TEST_CASE("unwritable output as root: a read-only file system or a FIFO or a name too long", "[badinput][io]") {
    // CI runs as root, so permission bits stop nothing; these do.
    ScratchDir dir;
    const ColorTarget image = gradient(16, 16);
    for (const auto& [ext, write] : kWriters) {
        const std::string name = std::string("out.") + ext;
        // procfs accepts no new files, not even from root.
        if (fs::is_directory("/proc/self")) {
            const fs::path p = fs::path("/proc") / ("tileshade_badinput_" + name);
            writeError(write, p, image);
            CHECK_FALSE(fs::exists(p));
        }
        // Renaming over a FIFO (or, as root, /dev/null) would replace it: refused.
        const fs::path fifo = dir.path / ("fifo." + std::string(ext));
        REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
        CHECK_THAT(writeError(write, fifo, image), Catch::Contains("not a regular file"));
        CHECK(fs::is_fifo(fifo));
        fs::remove(fifo);
        // A target name of 250 bytes exists, but its temporary sibling's would exceed
        // NAME_MAX: the write fails and the existing file keeps its old bytes.
        const fs::path longName = dir.write(std::string(246, 'n') + "." + ext, "old bytes");
        writeError(write, longName, image);
        CHECK(readBytes(longName) == Bytes{'o', 'l', 'd', ' ', 'b', 'y', 't', 'e', 's'});
        CHECK(dir.entries().size() == 1);  // no temporary left behind
        fs::remove(longName);
    }
}

TEST_CASE("unwritable output: an empty or oversized image leaves the existing file untouched", "[badinput][io]") {
    ScratchDir dir;
    for (const auto& [ext, write] : kWriters) {
        const fs::path p = dir.write(std::string("keep.") + ext, "old bytes");
        CHECK_THAT(writeError(write, p, ColorTarget()), Catch::Contains("empty"));
        CHECK_THAT(writeError(write, p, ColorTarget(kMaxImageExtent + 1, 1)), Catch::Contains("exceeds"));
        CHECK(readBytes(p).size() == 9);
        // And a good write replaces it whole, leaving no temporary.
        write(p, gradient(5, 3));
        CHECK(readBytes(p).size() > 9);
        CHECK(loadImageRgba8(p).width() == 5);
        CHECK(dir.entries().size() == 1);
        fs::remove(p);
    }
}
