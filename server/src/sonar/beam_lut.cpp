#include "sonar/beam_lut.hpp"

#include <algorithm>
#include <cmath>

namespace sonarsim::sonar {

PixelRay pixelRay(const render::ViewSpec& v, int col, int row) {
    PixelRay r;
    r.du = 2.0 * v.tanHalfWidth / v.width;
    r.dw = 2.0 * v.tanHalfHeight / v.height;
    r.u = -v.tanHalfWidth + (col + 0.5) * r.du;   // right (starboard) positive
    r.w = -v.tanHalfHeight + (row + 0.5) * r.dw;  // up positive
    const double q = 1.0 + r.u * r.u + r.w * r.w;
    r.azimuth = v.yaw + std::atan(r.u);
    r.elevation = std::atan2(r.w, std::sqrt(1.0 + r.u * r.u));
    r.solidAngle = r.du * r.dw / (q * std::sqrt(q));
    return r;
}

std::vector<PixelTap> buildBeamLut(const render::ViewSpec& v, const FlsConfig& c) {
    const double tanHalfAperture = std::tan(c.renderedAperture() / 2.0);
    const double start = -c.fovHorizontal / 2.0;
    const double spacing = c.beamSpacing();
    // Image-plane u of each beam edge that falls within this view.
    // Edges beyond this view (a beam wider than the view) are clamped short
    // of ±90°, where tan would wrap; they then lie outside every pixel.
    auto edgeU = [&](int edge) { return std::tan(std::clamp(start + edge * spacing - v.yaw, -1.5, 1.5)); };
    std::vector<PixelTap> taps;
    taps.reserve(static_cast<size_t>(v.width) * static_cast<size_t>(v.height));
    for (int row = 0; row < v.height; ++row) {
        for (int col = 0; col < v.width; ++col) {
            const PixelRay r = pixelRay(v, col, row);
            // Rows inside |elevation| <= aperture/2, at this column: |w| <= tan · sqrt(1 + u²).
            const double wEdge = tanHalfAperture * std::sqrt(1.0 + r.u * r.u);
            const double b0 = std::max(-0.5, (-wEdge - r.w) / r.dw);
            const double b1 = std::min(0.5, (wEdge - r.w) / r.dw);
            if (b1 <= b0) continue;
            const double aLo = std::atan(r.u - r.du / 2.0) + v.yaw, aHi = std::atan(r.u + r.du / 2.0) + v.yaw;
            const int first = std::max(0, static_cast<int>(std::floor((aLo - start) / spacing)));
            const int last = std::min(c.beams - 1, static_cast<int>(std::floor((aHi - start) / spacing)));
            for (int b = first; b <= last; ++b) {
                const double a0 = std::max(-0.5, (edgeU(b) - r.u) / r.du);
                const double a1 = std::min(0.5, (edgeU(b + 1) - r.u) / r.du);
                if (a1 <= a0) continue;
                taps.push_back(
                    {static_cast<std::uint32_t>(row * v.width + col), static_cast<std::uint32_t>(b),
                     static_cast<float>(r.solidAngle * (a1 - a0) * (b1 - b0) * c.verticalWeight(r.elevation)),
                     static_cast<float>((a0 + a1) / 2), static_cast<float>(a1 - a0), static_cast<float>((b0 + b1) / 2),
                     static_cast<float>(b1 - b0)});
            }
        }
    }
    return taps;
}

}  // namespace sonarsim::sonar
