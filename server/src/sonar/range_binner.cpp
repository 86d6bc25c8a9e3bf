#include "sonar/range_binner.hpp"

#include <algorithm>
#include <cmath>

#include "acoustics/backscatter.hpp"

namespace sonarsim::sonar {

void spreadOverBins(double lo, double hi, double energy, const RangeWindow& w, float* beamBins) {
    const double scale = w.bins / (w.maxRange - w.minRange);
    const double x0 = (lo - w.minRange) * scale;
    const double x1 = (hi - w.minRange) * scale;
    if (x1 < 0.0 || x0 >= w.bins) return;
    const double width = x1 - x0;
    if (width < 1e-9) {
        beamBins[static_cast<int>(x0)] += static_cast<float>(energy);
        return;
    }
    const int first = std::max(0, static_cast<int>(x0));
    const int last = std::min(w.bins - 1, static_cast<int>(x1));
    const double density = energy / width;
    for (int b = first; b <= last; ++b) {
        const double overlap = std::min(x1, b + 1.0) - std::max(x0, double(b));
        beamBins[b] += static_cast<float>(density * overlap);
    }
}

BinningStats accumulate(const render::GBuffer& g, const std::vector<PixelTap>& taps,
                        const RangeWindow& w, std::vector<float>& data) {
    BinningStats stats;
    const float* px = g.rgba.data();
    const float* grad = g.rangeGradient.data();
    for (const PixelTap& t : taps) {
        const float* p = px + 4 * static_cast<size_t>(t.pixel);
        if (p[3] == 0.0f) continue;
        const double cosInc = p[1];
        const double mu = p[2];
        const double gCol = grad[2 * static_cast<size_t>(t.pixel)];
        const double gRow = grad[2 * static_cast<size_t>(t.pixel) + 1];
        // The range at the tap's centre and its spread over the tap. A
        // linearised range is only meaningful while the spread is small
        // against the range itself; at grazing incidence it grows unbounded.
        const double range = p[0] + gCol * t.colCentre + gRow * t.rowCentre;
        const double spread =
            std::min(std::abs(gCol) * t.colWidth + std::abs(gRow) * t.rowWidth, 0.5 * static_cast<double>(p[0]));
        if (!std::isfinite(range) || !std::isfinite(cosInc) || !std::isfinite(mu) || !std::isfinite(spread)) {
            ++stats.rejected;
            continue;
        }
        const double lo = range - spread / 2.0;
        const double hi = range + spread / 2.0;
        if (hi < w.minRange || lo >= w.maxRange) continue;
        ++stats.hits;
        spreadOverBins(lo, hi, acoustics::lambertPatchIntensity(mu, cosInc, t.solidAngle), w,
                       data.data() + static_cast<size_t>(t.beam) * w.bins);
    }
    return stats;
}

}  // namespace sonarsim::sonar
