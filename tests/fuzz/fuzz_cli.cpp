// libFuzzer target: the command line (app/cli.hpp, ts::app::run) on arbitrary
// arguments. The bytes are argv after the program name, one argument per line.
//
// Every argument passes through CLI11 and then through every check of app/cli.cpp
// (sizes, factors, threads, frames, shards, poses, key scripts, camera paths, pixels,
// input and output paths), which all run before a scene is loaded. So that no input
// ever renders (seconds a frame) or writes a file, the harness appends
// `--model GUARD`, an OBJ file with no triangles: an invocation that passes every
// check stops at loading the model, with one error. A second --model from the input
// is a CLI11 error (options take one value), so the guard cannot be replaced.
// Checked on every input:
//   - exit 2 with exactly one line on stderr starting "tileshade: ", or exit 0 for
//     --help (its text on stdout, nothing on stderr);
//   - never exit 3 (an exception that is not an InputError: a missed check), no
//     crash, no sanitizer report, nothing rendered.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli.hpp"
#include "scene/errors.hpp"
#include "scene/mesh.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

constexpr size_t kMaxArguments = 64;

[[noreturn]] void fail(const char* what, const std::vector<std::string>& args, int rc, const std::string& out,
                       const std::string& err) {
    std::fprintf(stderr, "fuzz_cli: %s (exit %d)\n  argv:", what, rc);
    for (const std::string& a : args) std::fprintf(stderr, " [%s]", a.c_str());
    std::fprintf(stderr, "\n  stdout: %.400s\n  stderr: %.400s\n", out.c_str(), err.c_str());
    std::abort();
}

const std::filesystem::path& guardModel() {
    static const std::filesystem::path path = [] {
        const std::filesystem::path p = ts::fuzz::scratchFile("_guard.obj");
        const char text[] = "# fuzz_cli guard: vertices but no faces\nv 0 0 0\nv 1 0 0\nv 0 1 0\n";
        ts::fuzz::writeFile(p, reinterpret_cast<const uint8_t*>(text), sizeof text - 1);
        // The harness's own premise: this file must not load.
        try {
            ts::loadObj(p);
        } catch (const ts::InputError&) {
            return p;
        }
        std::fprintf(stderr, "fuzz_cli: the guard model %s loaded; the harness is broken\n", p.c_str());
        std::abort();
    }();
    return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::vector<std::string> args(1);
    for (size_t i = 0; i < size; ++i) {
        if (data[i] != '\n') {
            args.back() += char(data[i]);
        } else {
            if (args.size() == kMaxArguments) return 0;
            args.emplace_back();
        }
    }
    if (size == 0) args.clear();
    args.push_back("--model");
    args.push_back(guardModel().string());

    std::ostringstream out, err;
    const int rc = ts::app::run(args, out, err);
    const std::string o = out.str(), e = err.str();
    if (rc == 0) {
        // Only --help can succeed: everything else meets the guard.
        if (!e.empty() || o.find("Usage:") == std::string::npos) fail("exit 0 without --help", args, rc, o, e);
    } else if (rc == 2) {
        if (e.rfind("tileshade: ", 0) != 0) fail("the error does not start with 'tileshade: '", args, rc, o, e);
        if (e.find('\n') + 1 != e.size()) fail("not exactly one line on stderr", args, rc, o, e);
    } else {
        fail(rc == 3 ? "an internal error: an exception no check turned into an InputError" : "an unexpected exit code",
             args, rc, o, e);
    }
    return 0;
}
