#include "sonar/view_plan.hpp"

#include <algorithm>
#include <cmath>

namespace sonarsim::sonar {

namespace {
int pixelsFor(double tanHalf, double pitch) {
    const double n = std::ceil(2.0 * tanHalf / pitch - 1e-9);
    return static_cast<int>(std::clamp(n, double(ViewPlanRules::kMinPixels), double(ViewPlanRules::kMaxPixels)));
}
}  // namespace

std::vector<render::ViewSpec> planViews(const FlsConfig& c) {
    const int n = c.views.value_or(static_cast<int>(std::ceil(c.fovHorizontal / ViewPlanRules::kMaxViewSpan - 1e-9)));
    const double span = c.fovHorizontal / n;
    const double tanHalfWidth = std::tan(span / 2.0);
    const double tanHalfHeight = std::tan(c.renderedAperture() / 2.0) / std::cos(span / 2.0);
    double pitch = std::min(c.beamSpacing() / ViewPlanRules::kColumnsPerBeam, 2.0 * c.binLength() / c.maxRange);
    // One beam (an MSIS) keeps square pixels: its error falls with columns, not rows (reports/accuracy.md).
    const double rows = c.beams > 1 ? ViewPlanRules::kRowsPerPitch : 1.0;
    const double pixels = (2.0 * tanHalfWidth / pitch) * (2.0 * tanHalfHeight * rows / pitch);
    if (pixels > ViewPlanRules::kMaxPixelsPerView) pitch *= std::sqrt(pixels / ViewPlanRules::kMaxPixelsPerView);

    std::vector<render::ViewSpec> views(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) {
        render::ViewSpec& v = views[static_cast<size_t>(k)];
        v.yaw = -c.fovHorizontal / 2.0 + (k + 0.5) * span;
        v.tanHalfWidth = tanHalfWidth;
        v.tanHalfHeight = tanHalfHeight;
        if (c.renderSize) {
            v.width = c.renderSize->width;
            v.height = c.renderSize->height;
        } else {
            v.width = pixelsFor(tanHalfWidth, pitch);
            v.height = pixelsFor(tanHalfHeight, pitch / rows);
        }
    }
    return views;
}

}  // namespace sonarsim::sonar
