#include "sonar/range_binner.hpp"

#include <algorithm>
#include <cmath>

#include <stdexcept>

#include "acoustics/backscatter.hpp"

namespace sonarsim::sonar {

BinAccumulator::BinAccumulator(int beams, const RangeWindow& window)
    : window_(window), beams_(beams), diff_(static_cast<size_t>(beams) * (window.bins + 1), 0) {}

void BinAccumulator::clear() { std::fill(diff_.begin(), diff_.end(), 0); }

void BinAccumulator::merge(const BinAccumulator& other) {
    for (size_t i = 0; i < diff_.size(); ++i) diff_[i] += other.diff_[i];
}

void BinAccumulator::add(int beam, double lo, double hi, double energy) {
    if (beam < 0 || beam >= beams_) throw std::out_of_range("BinAccumulator::add: beam out of range");
    // A tap's energy is at most μ · 1 · 4π; more, or NaN, has no fixed-point value.
    if (!(energy >= 0.0 && energy < 64.0)) throw std::invalid_argument("BinAccumulator::add: energy out of [0, 64)");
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
            o[k] = static_cast<float>(static_cast<double>(running) * (1.0 / kUnitsPerEnergy));  // exact: a power of two
        }
    }
}

BinningStats accumulate(const render::GBuffer& g, const std::vector<PixelTap>& taps, BinAccumulator& acc) {
    BinningStats stats;
    const RangeWindow& w = acc.window();
    const float* px = g.rgba.data();
    const float* grad = g.rangeGradient.data();
    const float scale = static_cast<float>(w.bins / (w.maxRange - w.minRange));
    const float binOffset = static_cast<float>(w.minRange) * scale;
    for (const PixelTap& t : taps) {
        const float* p = px + 4 * static_cast<size_t>(t.pixel);
        if (p[3] == 0.0f) continue;
        const float gCol = grad[2 * static_cast<size_t>(t.pixel)];
        const float gRow = grad[2 * static_cast<size_t>(t.pixel) + 1];
        // The range at the tap's centre and its spread over the tap. A
        // linearised range is only meaningful while it stays close to the
        // pixel's own; at grazing incidence the gradient grows unbounded. So
        // the tap's interval is kept within [r/2, 3r/2] of the pixel's range r.
        const float shift = std::clamp(gCol * t.colCentre + gRow * t.rowCentre, -0.25f * p[0], 0.25f * p[0]);
        const float range = p[0] + shift;
        const float spread = std::min(std::abs(gCol) * t.colWidth + std::abs(gRow) * t.rowWidth, 0.5f * p[0]);
        const float energy = static_cast<float>(acoustics::lambertPatchIntensity(p[2], p[1], t.solidAngle));
        // NaN or infinity in any input poisons this sum.
        if (!std::isfinite(range + spread + energy)) {
            ++stats.rejected;
            continue;
        }
        const float x0 = (range - 0.5f * spread) * scale - binOffset;
        const float x1 = (range + 0.5f * spread) * scale - binOffset;
        if (x1 < 0.0f || x0 >= w.bins) continue;
        ++stats.hits;
        acc.addBinUnits(static_cast<int>(t.beam), x0, x1, energy);
    }
    return stats;
}

}  // namespace sonarsim::sonar
