#include "sonar/range_binner.hpp"

#include <algorithm>
#include <cmath>

#include "acoustics/backscatter.hpp"

namespace sonarsim::sonar {

namespace {
constexpr double kUnitsPerEnergy = 72057594037927936.0;  // 2^56
constexpr double kEnergyPerUnit = 1.0 / kUnitsPerEnergy;

// Energies are never negative, so adding ½ and truncating rounds them.
inline std::int64_t units(float energy) {
    return static_cast<std::int64_t>(static_cast<double>(energy) * kUnitsPerEnergy + 0.5);
}
}  // namespace

BinAccumulator::BinAccumulator(int beams, const RangeWindow& window)
    : window_(window), beams_(beams), diff_(static_cast<size_t>(beams) * (window.bins + 1), 0) {}

void BinAccumulator::clear() { std::fill(diff_.begin(), diff_.end(), 0); }

inline void BinAccumulator::addBinUnits(int beam, float x0, float x1, float energy) {
    const int bins = window_.bins;
    if (x1 < 0.0f || x0 >= bins) return;
    std::int64_t* d = diff_.data() + static_cast<size_t>(beam) * (bins + 1);
    const float width = x1 - x0;
    if (width < 1e-6f) {
        const int k = static_cast<int>(x0);
        const std::int64_t e = units(energy);
        d[k] += e;
        d[k + 1] -= e;
        return;
    }
    const int first = std::max(0, static_cast<int>(x0));
    const int last = std::min(bins - 1, static_cast<int>(x1));
    const float density = energy / width;
    // The first and last bins are partly covered, every bin between fully.
    // When first == last the four terms still add up to density · width.
    const std::int64_t eFirst = units(density * (first + 1.0f - std::max(x0, float(first))));
    const std::int64_t eLast = units(density * (std::min(x1, last + 1.0f) - last));
    const std::int64_t eFull = units(density);
    d[first] += eFirst;
    d[first + 1] += eFull - eFirst;
    d[last] += eLast - eFull;
    d[last + 1] -= eLast;
}

void BinAccumulator::add(int beam, double lo, double hi, double energy) {
    const double scale = window_.bins / (window_.maxRange - window_.minRange);
    addBinUnits(beam, static_cast<float>((lo - window_.minRange) * scale),
                static_cast<float>((hi - window_.minRange) * scale), static_cast<float>(energy));
}

void BinAccumulator::finish(std::vector<float>& out) const {
    const int bins = window_.bins;
    out.resize(static_cast<size_t>(beams_) * bins);
    for (int b = 0; b < beams_; ++b) {
        const std::int64_t* d = diff_.data() + static_cast<size_t>(b) * (bins + 1);
        float* o = out.data() + static_cast<size_t>(b) * bins;
        std::int64_t running = 0;
        for (int k = 0; k < bins; ++k) {
            running += d[k];
            o[k] = static_cast<float>(static_cast<double>(running) * kEnergyPerUnit);
        }
    }
}

BinningStats accumulate(const render::GBuffer& g, const std::vector<PixelTap>& taps, BinAccumulator& acc) {
    BinningStats stats;
    const RangeWindow& w = acc.window();
    const float* px = g.rgba.data();
    const float* grad = g.rangeGradient.data();
    const float scale = static_cast<float>(w.bins / (w.maxRange - w.minRange));
    const float offset = static_cast<float>(w.minRange) * scale;
    for (const PixelTap& t : taps) {
        const float* p = px + 4 * static_cast<size_t>(t.pixel);
        if (p[3] == 0.0f) continue;
        const float gCol = grad[2 * static_cast<size_t>(t.pixel)];
        const float gRow = grad[2 * static_cast<size_t>(t.pixel) + 1];
        // The range at the tap's centre and its spread over the tap. A
        // linearised range is only meaningful while the spread is small
        // against the range itself; at grazing incidence it grows unbounded.
        const float range = p[0] + gCol * t.colCentre + gRow * t.rowCentre;
        const float spread = std::min(std::abs(gCol) * t.colWidth + std::abs(gRow) * t.rowWidth, 0.5f * p[0]);
        const float energy = static_cast<float>(acoustics::lambertPatchIntensity(p[2], p[1], t.solidAngle));
        // NaN or infinity in any input poisons this sum.
        if (!std::isfinite(range + spread + energy)) {
            ++stats.rejected;
            continue;
        }
        const float x0 = (range - 0.5f * spread) * scale - offset;
        const float x1 = (range + 0.5f * spread) * scale - offset;
        if (x1 < 0.0f || x0 >= w.bins) continue;
        ++stats.hits;
        acc.addBinUnits(static_cast<int>(t.beam), x0, x1, energy);
    }
    return stats;
}

}  // namespace sonarsim::sonar
