#include "sonar/beam_lut.hpp"

#include <algorithm>
#include <cmath>

namespace sonarsim::sonar {

PixelRay pixelRay(const render::ViewSpec& v, int col, int row) {
    const double du = 2.0 * v.tanHalfWidth / v.width;
    const double dv = 2.0 * v.tanHalfHeight / v.height;
    const double u = -v.tanHalfWidth + (col + 0.5) * du;  // right (starboard) positive
    const double w = -v.tanHalfHeight + (row + 0.5) * dv; // up positive
    const double q = 1.0 + u * u + w * w;
    const double horizontal = std::sqrt(1.0 + u * u);
    PixelRay r;
    r.azimuth = v.yaw + std::atan(u);
    r.elevation = std::atan2(w, horizontal);
    r.solidAngle = du * dv / (q * std::sqrt(q));
    r.azimuthLo = v.yaw + std::atan(u - du / 2.0);
    r.azimuthHi = v.yaw + std::atan(u + du / 2.0);
    r.elevationLo = std::atan2(w - dv / 2.0, horizontal);
    r.elevationHi = std::atan2(w + dv / 2.0, horizontal);
    return r;
}

std::vector<PixelTap> buildBeamLut(const render::ViewSpec& v, const FlsConfig& c) {
    const double halfAperture = c.apertureVertical / 2.0;
    const double start = -c.fovHorizontal / 2.0;
    const double beamWidth = c.beamWidth();
    std::vector<PixelTap> taps;
    taps.reserve(static_cast<size_t>(v.width) * static_cast<size_t>(v.height));
    for (int row = 0; row < v.height; ++row) {
        for (int col = 0; col < v.width; ++col) {
            const PixelRay r = pixelRay(v, col, row);
            const double inAperture = std::min(r.elevationHi, halfAperture) - std::max(r.elevationLo, -halfAperture);
            if (inAperture <= 0.0) continue;
            const double elevationShare = inAperture / (r.elevationHi - r.elevationLo);
            const double span = r.azimuthHi - r.azimuthLo;
            const int first = std::max(0, static_cast<int>(std::floor((r.azimuthLo - start) / beamWidth)));
            const int last = std::min(c.beams - 1, static_cast<int>(std::floor((r.azimuthHi - start) / beamWidth)));
            for (int b = first; b <= last; ++b) {
                const double overlap = std::min(r.azimuthHi, start + (b + 1) * beamWidth) -
                                       std::max(r.azimuthLo, start + b * beamWidth);
                if (overlap <= 0.0) continue;
                taps.push_back({static_cast<std::uint32_t>(row * v.width + col), static_cast<std::uint32_t>(b),
                                static_cast<float>(r.solidAngle * elevationShare * overlap / span)});
            }
        }
    }
    return taps;
}

}  // namespace sonarsim::sonar
