// Image loading (stb_image, tinyexr) and atomic writing (stb_image_write, tinyexr).
// Files are read into memory first so every check (exists, regular, size, header
// dimensions) happens before a decoder allocates; writes go to a temporary sibling
// and are renamed over the target, so readers see the old file or the new, never half.
#include "scene/image_io.hpp"

#include <stb_image.h>
#include <stb_image_write.h>
#include <tinyexr.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "scene/errors.hpp"

namespace ts {
namespace {

namespace fs = std::filesystem;

// No asset we ship comes near this; it stops a stray multi-gigabyte file from being
// slurped into memory before the decoder even looks at it.
constexpr std::uintmax_t kMaxImageFileBytes = std::uintmax_t(1) << 30;

[[noreturn]] void fail(const char* verb, const fs::path& path, const std::string& problem) {
    throw InputError(std::string(verb) + " '" + path.string() + "': " + problem);
}
[[noreturn]] void failLoad(const fs::path& path, const std::string& problem) {
    fail("cannot load image", path, problem);
}
[[noreturn]] void failWrite(const fs::path& path, const std::string& problem) {
    fail("cannot write image", path, problem);
}

std::vector<unsigned char> readWholeFile(const fs::path& path) {
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (ec || !fs::exists(st)) failLoad(path, "no such file");
    if (fs::is_directory(st)) failLoad(path, "is a directory, not an image file");
    if (!fs::is_regular_file(st)) failLoad(path, "not a regular file");
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) failLoad(path, "cannot read its size: " + ec.message());
    if (size == 0) failLoad(path, "file is empty");
    if (size > kMaxImageFileBytes) failLoad(path, "file is larger than 1 GiB");

    std::ifstream in(path, std::ios::binary);
    if (!in) failLoad(path, std::string("cannot open: ") + std::strerror(errno));
    std::vector<unsigned char> bytes(static_cast<size_t>(size));
    in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size));
    if (in.gcount() != std::streamsize(size)) failLoad(path, "read error (file changed while reading?)");
    return bytes;
}

void checkExtent(const fs::path& path, int w, int h) {
    if (w < 1 || h < 1)
        failLoad(path, "zero dimensions " + std::to_string(w) + "x" + std::to_string(h));
    if (w > kMaxImageExtent || h > kMaxImageExtent)
        failLoad(path, "absurd dimensions " + std::to_string(w) + "x" + std::to_string(h) +
                           " (limit " + std::to_string(kMaxImageExtent) + ")");
}

std::string stbReason() {
    const char* r = stbi_failure_reason();
    return r ? std::string(r) : std::string("unknown error");
}

// ---- OpenEXR -------------------------------------------------------------------

bool isExr(const std::vector<unsigned char>& b) {
    return b.size() >= 4 && b[0] == 0x76 && b[1] == 0x2f && b[2] == 0x31 && b[3] == 0x01;
}

// tinyexr hands out malloc'ed messages that must go back through its own free.
std::string takeExrError(const char* err, int code) {
    std::string msg = err ? std::string(err) : "tinyexr error " + std::to_string(code);
    if (err) FreeEXRErrorMessage(err);
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == '\r')) msg.pop_back();
    return msg;
}

// Owns a parsed header; FreeEXRHeader is safe on an initialised, partly filled one.
struct ExrHeaderGuard {
    EXRHeader h;
    ExrHeaderGuard() { InitEXRHeader(&h); }
    ~ExrHeaderGuard() { FreeEXRHeader(&h); }
    ExrHeaderGuard(const ExrHeaderGuard&) = delete;
    ExrHeaderGuard& operator=(const ExrHeaderGuard&) = delete;
};

// Decodes through tinyexr's part-level API rather than LoadEXRFromMemory, which
// leaks its header when the pixel data is corrupt (tinyexr 1.0.1, seen under ASan).
std::vector<Rgba> decodeExr(const fs::path& path, const std::vector<unsigned char>& bytes, int& w, int& h) {
    EXRVersion version;
    int rc = ParseEXRVersionFromMemory(&version, bytes.data(), bytes.size());
    if (rc != TINYEXR_SUCCESS) failLoad(path, "not a decodable OpenEXR file (bad version header)");
    if (version.multipart || version.non_image) failLoad(path, "multi-part or deep OpenEXR is not supported");
    ExrHeaderGuard header;
    const char* err = nullptr;
    rc = ParseEXRHeaderFromMemory(&header.h, &version, bytes.data(), bytes.size(), &err);
    if (rc != TINYEXR_SUCCESS) failLoad(path, "not a decodable OpenEXR file: " + takeExrError(err, rc));
    if (header.h.tiled) failLoad(path, "tiled OpenEXR is not supported (write it as scanlines)");

    // The data window gives the size before any pixel allocation; 64-bit because a
    // hostile window can span the whole int range. Clamping only shapes the message.
    const long long ww = (long long)header.h.data_window.max_x - header.h.data_window.min_x + 1;
    const long long hh = (long long)header.h.data_window.max_y - header.h.data_window.min_y + 1;
    auto asInt = [](long long v) { return int(std::clamp(v, -1LL, (long long)kMaxImageExtent + 1)); };
    checkExtent(path, asInt(ww), asInt(hh));

    // Channels by name; HALF is widened to FLOAT exactly, FLOAT is kept as stored.
    int idx[4] = {-1, -1, -1, -1};  // R, G, B, A
    for (int c = 0; c < header.h.num_channels; ++c) {
        const int type = header.h.pixel_types[c];
        if (type == TINYEXR_PIXELTYPE_UINT) failLoad(path, "OpenEXR UINT channels are not supported");
        header.h.requested_pixel_types[c] = TINYEXR_PIXELTYPE_FLOAT;
        const char* name = header.h.channels[c].name;
        static const char* const kNames[4] = {"R", "G", "B", "A"};
        for (int k = 0; k < 4; ++k)
            if (std::strcmp(name, kNames[k]) == 0) idx[k] = c;
    }
    const bool grey = header.h.num_channels == 1;
    if (!grey && (idx[0] < 0 || idx[1] < 0 || idx[2] < 0))
        failLoad(path, "OpenEXR file has no R, G and B channels");

    EXRImage image;
    InitEXRImage(&image);
    // tinyexr sets num_channels only once the pixels decode, and on failure frees the
    // image with FreeEXRImage, which frees as many planes as num_channels says: left at
    // 0, a file whose pixel data is corrupt leaks every plane (LeakSanitizer, 1.0.1).
    image.num_channels = header.h.num_channels;
    err = nullptr;
    rc = LoadEXRImageFromMemory(&image, &header.h, bytes.data(), bytes.size(), &err);
    // On failure tinyexr has already freed the image (and FreeEXRImage does not null
    // its pointers, so freeing again would be a double free).
    if (rc != TINYEXR_SUCCESS) failLoad(path, "OpenEXR decoding failed: " + takeExrError(err, rc));
    struct ImageGuard {
        EXRImage* img;
        ~ImageGuard() { FreeEXRImage(img); }
    } imageGuard{&image};
    w = image.width;
    h = image.height;
    checkExtent(path, w, h);
    if (image.images == nullptr) failLoad(path, "OpenEXR file holds no scanline pixels");

    auto plane = [&](int c) { return reinterpret_cast<const float*>(image.images[c]); };
    std::vector<Rgba> texels(size_t(w) * size_t(h));
    if (grey) {
        const float* v = plane(0);
        for (size_t i = 0; i < texels.size(); ++i) texels[i] = {v[i], v[i], v[i], 1.0f};
        return texels;
    }
    const float *r = plane(idx[0]), *g = plane(idx[1]), *b = plane(idx[2]);
    const float* a = idx[3] >= 0 ? plane(idx[3]) : nullptr;
    for (size_t i = 0; i < texels.size(); ++i) texels[i] = {r[i], g[i], b[i], a ? a[i] : 1.0f};
    return texels;
}

// ---- stb_image ----------------------------------------------------------------

int stbLength(const fs::path& path, const std::vector<unsigned char>& bytes) {
    if (bytes.size() > size_t(std::numeric_limits<int>::max())) failLoad(path, "file too large for stb_image");
    return int(bytes.size());
}

// Two faults of stb_image 2.27 (Debian 12) in PNM (P5/P6) files, found by fuzzing
// under ASan: the pixel data is read without checking that it is all there (a
// truncated file decodes "successfully" to uninitialised memory), and a 16-bit file
// converted to another channel count overruns its buffer. So a PNM's length is
// checked here against its header, and a PNM is decoded with its own channel count
// and widened to RGBA by toRgba below. (Not every format: stb_image reports a PNG
// with a transparency chunk as one channel fewer than it returns.)
bool isPnm(const std::vector<unsigned char>& b) {
    return b.size() >= 2 && b[0] == 'P' && (b[1] == '5' || b[1] == '6');
}

void checkPnmLength(const fs::path& path, const std::vector<unsigned char>& b, int w, int h, int comp, bool wide) {
    if (!isPnm(b)) return;
    auto space = [](unsigned char c) { return c == ' ' || (c >= '\t' && c <= '\r'); };
    size_t pos = 2;
    for (int field = 0; field < 3; ++field) {  // width, height, maximum value
        for (;;) {
            while (pos < b.size() && space(b[pos])) ++pos;
            if (pos >= b.size() || b[pos] != '#') break;
            while (pos < b.size() && b[pos] != '\n' && b[pos] != '\r') ++pos;
        }
        while (pos < b.size() && b[pos] >= '0' && b[pos] <= '9') ++pos;
    }
    ++pos;  // the single whitespace byte before the pixels
    const size_t need = size_t(w) * size_t(h) * size_t(comp) * (wide ? 2 : 1);
    if (pos > b.size() || b.size() - pos < need)
        failLoad(path, "truncated: the header promises " + std::to_string(need) + " bytes of pixels, the file has " +
                           std::to_string(pos > b.size() ? 0 : b.size() - pos));
}

// stb_image reads past the end of a TGA or BMP as zeros, so a 17-byte TGA header
// "decodes" to millions of black pixels. Neither format compresses beyond 64 pixels
// a byte (TGA run-length packets of 128; BMP at 1 bit a pixel, 8), so a smaller file
// is truncated. TGA has no signature: it is what stb_image tries last.
void checkUncompressedLength(const fs::path& path, const std::vector<unsigned char>& b, int w, int h) {
    auto starts = [&](const char* magic, size_t n) { return b.size() >= n && std::memcmp(b.data(), magic, n) == 0; };
    const size_t pixels = size_t(w) * size_t(h);
    size_t need = 0;
    if (starts("BM", 2)) {
        need = 54 + pixels / 8;
    } else if (!(starts("\x89PNG", 4) || starts("\xff\xd8", 2) || starts("GIF8", 4) || starts("8BPS", 4) ||
                 starts("\x53\x80\xf6\x34", 4) || starts("#?", 2) || isPnm(b))) {
        need = 18 + pixels / 64;  // TGA
    }
    if (b.size() < need)
        failLoad(path, "truncated: a " + std::to_string(w) + "x" + std::to_string(h) + " image needs at least " +
                           std::to_string(need) + " bytes, the file has " + std::to_string(b.size()));
}

// Pixels of `comp` channels (grey, grey + alpha, RGB, RGBA) as RGBA; a missing alpha
// is `opaque`, grey is replicated (what stb_image's own conversion does).
template <class T> std::vector<T> toRgba(const T* px, size_t n, int comp, T opaque) {
    std::vector<T> out(4 * n);
    for (size_t i = 0; i < n; ++i) {
        const T* p = px + size_t(comp) * i;
        T* o = out.data() + 4 * i;
        if (comp <= 2) o[0] = o[1] = o[2] = p[0];
        else o[0] = p[0], o[1] = p[1], o[2] = p[2];
        o[3] = comp == 2 ? p[1] : comp == 4 ? p[3] : opaque;
    }
    return out;
}

// A PNG's size is in its first chunk. stb_image refuses a huge or empty one with a
// reason that is then lost ("unknown image type", after trying every other format),
// so the size is checked here first and the message names it.
void checkPngHeader(const fs::path& path, const std::vector<unsigned char>& b) {
    static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
    if (b.size() < 8 || std::memcmp(b.data(), kSignature, 8) != 0) return;
    // Signature, then the IHDR chunk: length, type, 13 bytes of data, CRC.
    if (b.size() < 33) failLoad(path, "truncated PNG: the file ends inside its header");
    if (std::memcmp(b.data() + 12, "IHDR", 4) != 0) return;
    auto be32 = [&](size_t at) {
        return (std::uint32_t(b[at]) << 24) | (std::uint32_t(b[at + 1]) << 16) | (std::uint32_t(b[at + 2]) << 8) |
               std::uint32_t(b[at + 3]);
    };
    auto asInt = [](std::uint32_t v) { return int(std::min<std::uint32_t>(v, std::uint32_t(kMaxImageExtent) + 1)); };
    checkExtent(path, asInt(be32(16)), asInt(be32(20)));
}

// stb_image 2.27 returns 16-bit PNM samples in file byte order; PNM stores them
// big-endian (most significant byte first).
void fixPnm16ByteOrder(const std::vector<unsigned char>& b, std::uint16_t* px, size_t count) {
    if (!isPnm(b)) return;
    for (size_t i = 0; i < count; ++i) {
        unsigned char bytes[2];
        std::memcpy(bytes, &px[i], 2);
        px[i] = std::uint16_t((unsigned(bytes[0]) << 8) | unsigned(bytes[1]));
    }
}

Texture2D decodeStbRgba8(const fs::path& path, const std::vector<unsigned char>& bytes) {
    const int len = stbLength(path, bytes);
    int w = 0, h = 0, comp = 0;
    checkPngHeader(path, bytes);
    if (!stbi_info_from_memory(bytes.data(), len, &w, &h, &comp))
        failLoad(path, "not a decodable image (" + stbReason() + ")");
    checkExtent(path, w, h);
    const bool wide = stbi_is_16_bit_from_memory(bytes.data(), len) != 0;
    checkPnmLength(path, bytes, w, h, comp, wide);
    checkUncompressedLength(path, bytes, w, h);
    const bool pnm = isPnm(bytes);
    if (pnm && wide) {  // stb_image's own 16-to-8 conversion would keep the wrong byte
        stbi_us* raw = stbi_load_16_from_memory(bytes.data(), len, &w, &h, &comp, 0);
        if (!raw) failLoad(path, "decoding failed (" + stbReason() + "); truncated or corrupt?");
        std::unique_ptr<stbi_us, decltype(&stbi_image_free)> owned(raw, &stbi_image_free);
        checkExtent(path, w, h);
        if (comp < 1 || comp > 4) failLoad(path, "unsupported channel count " + std::to_string(comp));
        const size_t samples = size_t(w) * size_t(h) * size_t(comp);
        fixPnm16ByteOrder(bytes, raw, samples);
        std::vector<std::uint8_t> high(samples);
        for (size_t i = 0; i < samples; ++i) high[i] = std::uint8_t(raw[i] >> 8);
        return Texture2D::fromRgba8(w, h, toRgba<std::uint8_t>(high.data(), size_t(w) * size_t(h), comp, 255));
    }
    unsigned char* px = stbi_load_from_memory(bytes.data(), len, &w, &h, &comp, pnm ? 0 : 4);
    if (!px) failLoad(path, "decoding failed (" + stbReason() + "); truncated or corrupt?");
    std::unique_ptr<unsigned char, decltype(&stbi_image_free)> owned(px, &stbi_image_free);
    checkExtent(path, w, h);
    const size_t n = size_t(w) * size_t(h);
    if (!pnm) return Texture2D::fromRgba8(w, h, std::vector<std::uint8_t>(px, px + 4 * n));
    if (comp < 1 || comp > 4) failLoad(path, "unsupported channel count " + std::to_string(comp));
    return Texture2D::fromRgba8(w, h, toRgba<std::uint8_t>(px, n, comp, 255));
}

// ---- writing -------------------------------------------------------------------

// A hidden sibling: same directory, so rename() is atomic (same file system), and a
// per-process counter so two writers in one process never share a temporary.
fs::path temporarySibling(const fs::path& target) {
    static std::atomic<unsigned> counter{0};
    // Appended piece by piece: GCC 12 at -O3 reports a false -Wrestrict overlap in
    // "literal" + std::string (CMakeLists.txt).
    std::string name = ".";
    name.append(target.filename().string()).append(".tmp.").append(std::to_string(::getpid())).append(".");
    name.append(std::to_string(counter.fetch_add(1)));
    return target.parent_path() / name;
}

void checkWritable(const fs::path& path, const ColorTarget& image) {
    if (path.filename().empty()) failWrite(path, "no file name");
    if (image.width() < 1 || image.height() < 1) failWrite(path, "the image is empty (0 pixels)");
    if (image.width() > kMaxImageExtent || image.height() > kMaxImageExtent)
        failWrite(path, "image " + std::to_string(image.width()) + "x" + std::to_string(image.height()) +
                            " exceeds the limit of " + std::to_string(kMaxImageExtent));
    const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        failWrite(path, "directory '" + dir.string() + (fs::exists(dir, ec) ? "' is not a directory" : "' does not exist"));
    const fs::file_status st = fs::status(path, ec);
    if (fs::is_directory(st)) failWrite(path, "is a directory");
    // Renaming over a device or a FIFO (as root: /dev/null) would replace it.
    if (fs::exists(st) && !fs::is_regular_file(st)) failWrite(path, "exists and is not a regular file");
}

// Runs `write(tmp)` (returns an empty string on success, else the problem), then
// renames tmp over path. On any failure the temporary is removed.
template <class WriteFn> void writeAtomically(const fs::path& path, WriteFn&& write) {
    const fs::path tmp = temporarySibling(path);
    std::error_code ec;
    const std::string problem = write(tmp);
    if (!problem.empty()) {
        fs::remove(tmp, ec);
        failWrite(path, problem);
    }
    fs::rename(tmp, path, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        failWrite(path, "cannot rename the temporary file into place: " + ec.message());
    }
}

}  // namespace

Texture2D loadImageRgba8(const fs::path& path) {
    const std::vector<unsigned char> bytes = readWholeFile(path);
    if (!isExr(bytes)) return decodeStbRgba8(path, bytes);
    int w = 0, h = 0;
    const std::vector<Rgba> f = decodeExr(path, bytes, w, h);
    std::vector<std::uint8_t> out(4 * f.size());
    for (size_t i = 0; i < f.size(); ++i) {
        out[4 * i + 0] = floatToUnorm8(f[i].r);
        out[4 * i + 1] = floatToUnorm8(f[i].g);
        out[4 * i + 2] = floatToUnorm8(f[i].b);
        out[4 * i + 3] = floatToUnorm8(f[i].a);
    }
    return Texture2D::fromRgba8(w, h, std::move(out));
}

Texture2D loadImageFloat(const fs::path& path) {
    const std::vector<unsigned char> bytes = readWholeFile(path);
    if (isExr(bytes)) {
        int w = 0, h = 0;
        std::vector<Rgba> texels = decodeExr(path, bytes, w, h);
        return Texture2D::fromFloat(w, h, std::move(texels));
    }
    const int len = stbLength(path, bytes);
    int w = 0, h = 0, comp = 0;
    checkPngHeader(path, bytes);
    if (!stbi_info_from_memory(bytes.data(), len, &w, &h, &comp))
        failLoad(path, "not a decodable image (" + stbReason() + ")");
    checkExtent(path, w, h);
    // Texels are allocated only once the decoder has succeeded: a 30-byte header can
    // claim 16384 x 16384 (4 GiB of float RGBA).
    std::vector<Rgba> texels;
    if (stbi_is_hdr_from_memory(bytes.data(), len)) {
        float* px = stbi_loadf_from_memory(bytes.data(), len, &w, &h, &comp, 4);
        if (!px) failLoad(path, "decoding failed (" + stbReason() + "); truncated or corrupt?");
        std::unique_ptr<float, decltype(&stbi_image_free)> owned(px, &stbi_image_free);
        checkExtent(path, w, h);
        const size_t n = size_t(w) * size_t(h);
        texels.resize(n);
        for (size_t i = 0; i < n; ++i) texels[i] = {px[4 * i], px[4 * i + 1], px[4 * i + 2], px[4 * i + 3]};
    } else if (stbi_is_16_bit_from_memory(bytes.data(), len)) {
        checkPnmLength(path, bytes, w, h, comp, true);
        checkUncompressedLength(path, bytes, w, h);
        const bool pnm = isPnm(bytes);
        stbi_us* raw = stbi_load_16_from_memory(bytes.data(), len, &w, &h, &comp, pnm ? 0 : 4);
        if (!raw) failLoad(path, "decoding failed (" + stbReason() + "); truncated or corrupt?");
        std::unique_ptr<stbi_us, decltype(&stbi_image_free)> owned(raw, &stbi_image_free);
        checkExtent(path, w, h);
        const size_t n = size_t(w) * size_t(h);
        if (pnm && (comp < 1 || comp > 4)) failLoad(path, "unsupported channel count " + std::to_string(comp));
        if (pnm) fixPnm16ByteOrder(bytes, raw, n * size_t(comp));
        const std::vector<stbi_us> px = pnm ? toRgba<stbi_us>(raw, n, comp, 65535) : std::vector<stbi_us>(raw, raw + 4 * n);
        texels.resize(n);
        auto f = [](stbi_us k) { return float(k) / 65535.0f; };
        for (size_t i = 0; i < n; ++i)
            texels[i] = {f(px[4 * i]), f(px[4 * i + 1]), f(px[4 * i + 2]), f(px[4 * i + 3])};
    } else {
        // Decode to bytes and convert ourselves: stbi_loadf would apply its 2.2 gamma.
        const Texture2D t = decodeStbRgba8(path, bytes);
        texels.resize(size_t(t.width()) * size_t(t.height()));
        for (int y = 0; y < t.height(); ++y)
            for (int x = 0; x < t.width(); ++x) texels[size_t(y) * size_t(t.width()) + size_t(x)] = t.fetch(x, y);
        return Texture2D::fromFloat(t.width(), t.height(), std::move(texels));
    }
    return Texture2D::fromFloat(w, h, std::move(texels));
}

void writePng(const fs::path& path, const ColorTarget& image, bool keepAlpha) {
    checkWritable(path, image);
    const int w = image.width(), h = image.height();
    std::vector<unsigned char> bytes(4 * size_t(w) * size_t(h));
    for (int y = 0; y < h; ++y) {
        const Rgba* row = image.row(y);
        unsigned char* out = bytes.data() + 4 * size_t(y) * size_t(w);
        for (int x = 0; x < w; ++x) {
            out[4 * x + 0] = floatToUnorm8(row[x].r);
            out[4 * x + 1] = floatToUnorm8(row[x].g);
            out[4 * x + 2] = floatToUnorm8(row[x].b);
            out[4 * x + 3] = keepAlpha ? floatToUnorm8(row[x].a) : 255;
        }
    }
    writeAtomically(path, [&](const fs::path& tmp) -> std::string {
        errno = 0;
        if (!stbi_write_png(tmp.c_str(), w, h, 4, bytes.data(), 4 * w))
            return "PNG encoding or writing the temporary file '" + tmp.string() + "' failed" +
                   (errno != 0 ? std::string(": ") + std::strerror(errno) : std::string());
        return {};
    });
}

void writeExr(const fs::path& path, const ColorTarget& image) {
    checkWritable(path, image);
    const int w = image.width(), h = image.height();
    std::vector<float> data(4 * size_t(w) * size_t(h));
    const std::vector<Rgba>& t = image.texels();
    for (size_t i = 0; i < t.size(); ++i) {
        data[4 * i + 0] = t[i].r;
        data[4 * i + 1] = t[i].g;
        data[4 * i + 2] = t[i].b;
        data[4 * i + 3] = t[i].a;
    }
    // What SaveEXR would write (channels A, B, G, R as FLOAT, bit-exact; ZIP unless the
    // image is under 16x16), encoded in memory and written here: SaveEXR leaks its
    // header when the file cannot be opened (tinyexr 1.0.1, seen under LeakSanitizer).
    std::vector<float> planes[4];
    for (int c = 0; c < 4; ++c) {
        planes[c].resize(t.size());
        for (size_t i = 0; i < t.size(); ++i) planes[c][i] = data[4 * i + size_t(3 - c)];
    }
    float* planePointers[4] = {planes[0].data(), planes[1].data(), planes[2].data(), planes[3].data()};
    EXRChannelInfo channels[4] = {};
    int pixelTypes[4], requestedTypes[4];
    for (int c = 0; c < 4; ++c) {
        channels[c].name[0] = "ABGR"[c];
        pixelTypes[c] = requestedTypes[c] = TINYEXR_PIXELTYPE_FLOAT;
    }
    EXRHeader header;
    InitEXRHeader(&header);
    header.compression_type = (w < 16 && h < 16) ? TINYEXR_COMPRESSIONTYPE_NONE : TINYEXR_COMPRESSIONTYPE_ZIP;
    header.num_channels = 4;
    header.channels = channels;
    header.pixel_types = pixelTypes;
    header.requested_pixel_types = requestedTypes;
    EXRImage exr;
    InitEXRImage(&exr);
    exr.num_channels = 4;
    exr.width = w;
    exr.height = h;
    exr.images = reinterpret_cast<unsigned char**>(planePointers);
    unsigned char* encoded = nullptr;
    const char* err = nullptr;
    const size_t size = SaveEXRImageToMemory(&exr, &header, &encoded, &err);
    struct Free {
        void operator()(unsigned char* p) const { std::free(p); }
    };
    const std::unique_ptr<unsigned char, Free> owned(encoded);
    if (size == 0 || !encoded) failWrite(path, "OpenEXR encoding failed: " + takeExrError(err, 0));

    writeAtomically(path, [&](const fs::path& tmp) -> std::string {
        errno = 0;
        std::FILE* f = std::fopen(tmp.c_str(), "wb");
        if (!f) return "cannot create the temporary file '" + tmp.string() + "': " + std::strerror(errno);
        const bool written = std::fwrite(encoded, 1, size, f) == size;
        const int writeErrno = errno;
        if (std::fclose(f) != 0 || !written)
            return "writing the temporary file '" + tmp.string() + "' failed: " +
                   std::strerror(written ? errno : writeErrno);
        return {};
    });
}

}  // namespace ts
