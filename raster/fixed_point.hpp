// Numeric conventions of the rasteriser, with the derivations beside them.
// Every stage that snaps, bins or evaluates edge functions takes its limits from
// here, so a change of precision is one edit (D3D11.3 functional spec 3.4, 15.16).
#pragma once

#include <cmath>
#include <cstdint>

namespace ts {

// D3D11: vertex positions snap to 16.8 fixed point (8 fractional bits), rounding to
// nearest even.
inline constexpr int kSubpixelBits = 8;
inline constexpr int kSubpixelOne = 1 << kSubpixelBits;   // 256
inline constexpr int kSubpixelHalf = kSubpixelOne / 2;    // pixel centre offset

// Guard band. Snapped coordinates stay within +-kGuardBandPixels, so
//   |X| <= 2^14 * 2^8 = 2^22 and any coordinate difference <= 2^23.
// An edge function E = A*px + B*py + C has |A|,|B| <= 2^23 and sample positions
// |px|,|py| <= 2^22 (the target is inside the guard band), so |A*px| <= 2^45,
// |C| <= 2^46 and |E| <= 2^47: exact in int64 and, with 6 bits to spare, exact in
// double (53-bit mantissa). The tile loop evaluates E in double lanes for that
// reason; every value it sees is an integer, so the top-left rule is exact.
inline constexpr int kGuardBandPixels = 1 << 14;
// Clipping targets a slightly smaller band so that float rounding in the viewport
// transform of a clipped vertex can never push it past the fixed-point limit.
inline constexpr float kClipGuardBandPixels = 16000.0f;
// Largest render target: its sample positions must lie inside the guard band.
inline constexpr int kMaxTargetSize = 8192;
// Clip-space w below this is clipped away: it keeps 1/w finite (x, y, z are already
// bounded by |x| <= g*w and 0 <= z <= w).
inline constexpr float kMinClipW = 1e-30f;
// There is no upper limit on w, but when all three 1/w of a triangle are below 2^-64
// setup multiplies them by 2^64 (exact), so the interpolated sum of l_i / w_i stays far
// from the denormals and its reciprocal cannot overflow (setup.hpp).
inline constexpr float kLargeInvWThreshold = 0x1p-64f;
inline constexpr float kLargeInvWFactor = 0x1p64f;

// Round to nearest even (the default FP environment) and convert. x * 256 is exact
// in float, so this is the single rounding the spec asks for.
inline int32_t snapToFixed(float screenCoord) {
    return static_cast<int32_t>(std::nearbyint(screenCoord * float(kSubpixelOne)));
}

// The subpixel-precision knob: snap to 8 - coarseShift fractional bits (still
// round to nearest even), expressed in the same 16.8 units.
inline int32_t snapToFixed(float screenCoord, int coarseShift) {
    if (coarseShift == 0) return snapToFixed(screenCoord);
    const float scale = float(1 << (kSubpixelBits - coarseShift));
    return static_cast<int32_t>(std::nearbyint(screenCoord * scale)) * (1 << coarseShift);
}

// Fixed-point coordinate of pixel x's sample point (its centre).
inline constexpr int64_t pixelCentreFixed(int pixel) { return int64_t(pixel) * kSubpixelOne + kSubpixelHalf; }

}  // namespace ts
