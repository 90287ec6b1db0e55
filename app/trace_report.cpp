// Text and JSON writers for pixel history.
#include "app/trace_report.hpp"

#include <cmath>
#include <cstdio>

namespace ts::app {

namespace {

std::string number(float v, int digits) {
    if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*g", digits, double(v));
    return buf;
}

// append() rather than "literal" + std::string: GCC 12's false -Wrestrict at -O3
// (CMakeLists.txt).
std::string tuple(const float* v, size_t n) {
    std::string s = "(";
    for (size_t i = 0; i < n; ++i) s.append(i ? ", " : "").append(number(v[i], 6));
    return s + ")";
}

std::string tuple(const Rgba& c) {
    const float v[4] = {c.r, c.g, c.b, c.a};
    return tuple(v, 4);
}

std::string jsonNumber(float v) { return std::isfinite(v) ? number(v, 9) : "null"; }

std::string jsonArray(const float* v, size_t n) {
    std::string s = "[";
    for (size_t i = 0; i < n; ++i) s.append(i ? "," : "").append(jsonNumber(v[i]));
    return s + "]";
}

std::string jsonArray(const Rgba& c) {
    const float v[4] = {c.r, c.g, c.b, c.a};
    return jsonArray(v, 4);
}

std::string jsonString(const std::string& text) {
    std::string s = "\"";
    for (char ch : text) {
        if (ch == '"' || ch == '\\') {
            s += '\\';
            s += ch;
        } else if (static_cast<unsigned char>(ch) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", unsigned(ch));
            s += buf;
        } else {
            s += ch;
        }
    }
    return s + "\"";
}

}  // namespace

void writeTraceText(std::ostream& out, const PixelTrace& trace, const TraceContext& c) {
    out << "pixel (" << trace.x << ", " << trace.y << ") of the " << c.width << "x" << c.height << " frame, scene "
        << c.scene << ", view " << c.view << ": " << trace.fragments.size() << " fragment"
        << (trace.fragments.size() == 1 ? "" : "s") << "\n";
    out << "(each pass's own target at that pixel: the shadow maps and the half-size blur buffer are other places)\n";
    std::string lastPass;
    for (size_t i = 0; i < trace.fragments.size(); ++i) {
        const FragmentRecord& f = trace.fragments[i];
        if (i == 0 || f.pass != lastPass) out << "\npass '" << f.pass << "'\n";
        lastPass = f.pass;
        out << "  #" << i << "  primitive " << f.primitiveId << "\n";
        const size_t n = f.inputs.size();
        if (n >= 4) {
            out << "    svPosition " << tuple(f.inputs.data(), 4) << "\n";
            if (n > 4) out << "    varyings   " << tuple(f.inputs.data() + 4, n - 4) << "\n";
        } else {
            out << "    inputs     " << tuple(f.inputs.data(), n) << "\n";
        }
        out << "    output     " << tuple(f.output) << "\n";
        out << "    depth      " << number(f.depth, 9) << " vs stored " << number(f.storedDepth, 9) << ": "
            << (f.depthPassed ? "passed" : "failed") << "\n";
        out << "    written    " << tuple(f.before) << " -> " << tuple(f.after)
            << (f.before == f.after ? "  (unchanged)" : "") << "\n";
    }
    out << "\nfinal pixel  " << tuple(c.finalPixel) << "\n";
}

void writeTraceJson(std::ostream& out, const PixelTrace& trace, const TraceContext& c) {
    out << "{\"pixel\":[" << trace.x << "," << trace.y << "],\"size\":[" << c.width << "," << c.height
        << "],\"scene\":" << jsonString(c.scene) << ",\"view\":" << jsonString(c.view) << ",\"fragments\":[";
    for (size_t i = 0; i < trace.fragments.size(); ++i) {
        const FragmentRecord& f = trace.fragments[i];
        out << (i ? ",\n" : "\n") << "{\"pass\":" << jsonString(f.pass) << ",\"primitive\":" << f.primitiveId
            << ",\"inputs\":" << jsonArray(f.inputs.data(), f.inputs.size()) << ",\"output\":" << jsonArray(f.output)
            << ",\"depth\":" << jsonNumber(f.depth) << ",\"storedDepth\":" << jsonNumber(f.storedDepth)
            << ",\"depthPassed\":" << (f.depthPassed ? "true" : "false") << ",\"before\":" << jsonArray(f.before)
            << ",\"after\":" << jsonArray(f.after) << "}";
    }
    out << "],\n\"final\":" << jsonArray(c.finalPixel) << "}\n";
}

}  // namespace ts::app
