// How far one image is from another, as the speed-for-accuracy study reports it:
// over the RGB channels of every pixel (alpha holds depth in several of the frame's
// buffers and is not a colour), in double.
#pragma once

#include "raster/target.hpp"

namespace ts {

struct ImageError {
    double maxAbs = 0.0;             // largest |a - b| of any channel
    double rmse = 0.0;               // sqrt(mean over channels of (a - b)^2)
    double psnrDb = 0.0;             // 10 log10(1 / mse), peak 1; +inf when identical
    double fractionDiffering = 0.0;  // pixels whose RGB differ in any bit
    bool comparable = false;         // false: the sizes differ, nothing else is set
};

ImageError compareImages(const ColorTarget& a, const ColorTarget& reference);

}  // namespace ts
