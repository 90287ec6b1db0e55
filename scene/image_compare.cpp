#include "scene/image_compare.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace ts {

ImageError compareImages(const ColorTarget& a, const ColorTarget& reference) {
    ImageError e;
    if (a.width() != reference.width() || a.height() != reference.height()) return e;
    e.comparable = true;
    const size_t pixels = a.texels().size();
    if (pixels == 0) return e;
    double sumSquares = 0.0;
    size_t differing = 0;
    for (size_t i = 0; i < pixels; ++i) {
        const Rgba& p = a.texels()[i];
        const Rgba& q = reference.texels()[i];
        const float pc[3] = {p.r, p.g, p.b}, qc[3] = {q.r, q.g, q.b};
        // Bits, not values: -0 vs +0 and NaN payloads count as differing.
        if (std::memcmp(pc, qc, sizeof pc) != 0) ++differing;
        for (int c = 0; c < 3; ++c) {
            const double d = double(pc[c]) - double(qc[c]);
            e.maxAbs = std::fmax(e.maxAbs, std::fabs(d));
            sumSquares += d * d;
        }
    }
    const double mse = sumSquares / double(3 * pixels);
    e.rmse = std::sqrt(mse);
    e.psnrDb = mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
    e.fractionDiffering = double(differing) / double(pixels);
    return e;
}

}  // namespace ts
