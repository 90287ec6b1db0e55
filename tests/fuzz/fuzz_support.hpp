// Shared by the fuzz targets: a per-process temporary file for loaders that take a
// path (the loaders' own checks on the file are part of what is fuzzed); for the
// rasteriser targets, cleared targets and the abort that reports a broken invariant.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "raster/target.hpp"

namespace ts::fuzz {

// Under /dev/shm when there is one: a write per execution, kept off the disk.
inline std::filesystem::path scratchFile(const char* extension) {
    std::error_code ec;
    const std::filesystem::path dir =
        std::filesystem::is_directory("/dev/shm", ec) ? std::filesystem::path("/dev/shm")
                                                      : std::filesystem::temp_directory_path();
    return dir / ("tileshade_fuzz_" + std::to_string(::getpid()) + extension);
}

inline void writeFile(const std::filesystem::path& path, const uint8_t* data, size_t size) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) __builtin_trap();  // the harness itself is broken: say so loudly
    if (size > 0 && std::fwrite(data, 1, size, f) != size) __builtin_trap();
    std::fclose(f);
}

// A broken invariant: libFuzzer keeps the input that made it.
[[noreturn]] inline void fail(const char* target, const char* what) {
    std::fprintf(stderr, "%s: %s\n", target, what);
    std::abort();
}

// Colour cleared to 0 and depth to 1, as every rasteriser target's frames start.
struct ClearedFrame {
    ColorTarget color;
    DepthTarget depth;
    ClearedFrame(int w, int h) : color(w, h), depth(w, h) {
        color.clear({0.0f, 0.0f, 0.0f, 0.0f});
        depth.clear(1.0f);
    }
};

}  // namespace ts::fuzz
