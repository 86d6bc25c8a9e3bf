#include "sonar/range_binner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "acoustics/backscatter.hpp"
#include "acoustics/cerqueira.hpp"
#include "acoustics/speckle.hpp"
#include "geometry/pose.hpp"

namespace sonarsim::sonar {

BinAccumulator::BinAccumulator(int beams, const RangeWindow& window)
    : window_(window),
      beams_(beams),
      stride_(static_cast<size_t>(beams)),
      diff_(static_cast<size_t>(beams) * (window.bins + 3), 0) {}

void BinAccumulator::add(int beam, double lo, double hi, double energy) {
    if (beam < 0 || beam >= beams_) throw std::out_of_range("BinAccumulator::add: beam out of range");
    // A tap's energy is at most μ · 1 · 4π; more, or NaN, has no fixed-point value.
    if (!(energy >= 0.0 && energy < 64.0)) throw std::invalid_argument("BinAccumulator::add: energy out of [0, 64)");
    const double scale = window_.bins / (window_.maxRange - window_.minRange);
    addBinUnits(beam, static_cast<float>((lo - window_.minRange) * scale),
                static_cast<float>((hi - window_.minRange) * scale), static_cast<float>(energy));
}

void BinAccumulator::addBinUnits(int beam, float x0, float x1, float energy) {
    const int bins = window_.bins;
    if (!(x1 >= 0.0f) || !(x0 < bins)) return;  // also refuses NaN
    const float width = x1 - x0;
    if (width < 1e-6f) return addToBin(beam, std::max(0, static_cast<int>(x0)), units(energy));
    // Clamped before the casts, which are undefined out of int range.
    const int first = static_cast<int>(std::max(x0, 0.0f));
    const int last = static_cast<int>(std::min(x1, bins - 0.5f));
    // Every term is `energy` times a fraction of the interval, so none
    // exceeds `energy`, however narrow the interval.
    const float share = energy / width;  // per bin unit; times a fraction ≤ width, or alone when width > 1
    if (first == last)
        return addToBin(beam, first, units(share * (std::min(x1, first + 1.0f) - std::max(x0, float(first)))));
    // The first and last bins are partly covered, every bin between fully.
    addToBin(beam, first, units(share * (first + 1.0f - std::max(x0, float(first)))));
    addToBin(beam, last, units(share * (std::min(x1, last + 1.0f) - last)));
    if (last > first + 1) {
        // A plateau over bins first + 1 … last − 1.
        const std::uint64_t full = std::uint64_t(units(share));
        *cell(first + 1, beam) += full;
        *cell(first + 2, beam) -= full;
        *cell(last, beam) -= full;
        *cell(last + 1, beam) += full;
    }
}

void BinAccumulator::addTrapezoidAtEdge(int beam, float x0, float x1, float ramp, float energy) {
    if (!(x1 >= 0.0f) || !(x0 < window_.bins)) return;  // also refuses NaN
    const float w = x1 - x0;
    if (!(w >= 1e-6f) || !(ramp >= 1e-3f * w) || std::floor(x0) == std::floor(x1))
        return addBinUnits(beam, x0, x1, energy);
    addTrapezoidByBins(beam, x0, x1, std::min(ramp, 0.5f * w), energy);
}

void BinAccumulator::addTrapezoidByBins(int beam, double x0, double x1, double ramp, double energy) {
    // The share of the energy below x: quadratic on the ramps, linear on the plateau.
    const double w = x1 - x0, plateau = energy / (w - ramp);
    const auto below = [&](double x) {
        const double t = std::clamp(x - x0, 0.0, w);
        if (t <= ramp) return plateau * t * t / (2.0 * ramp);
        if (t < w - ramp) return plateau * (t - ramp / 2.0);
        const double rest = w - t;
        return energy - plateau * rest * rest / (2.0 * ramp);
    };
    const int first = static_cast<int>(std::max(0.0, std::floor(x0)));
    const int last = static_cast<int>(std::min(double(window_.bins - 1), std::floor(x1)));
    for (int k = first; k <= last; ++k) {
        const double e = below(k + 1.0) - below(double(k));
        if (e > 0.0) addToBin(beam, k, units(e));
    }
}

void BinAccumulator::clearBeams(int first, int end) {
    for (int k = 0; k < window_.bins + 3; ++k)
        std::fill(cell(k, first), cell(k, first) + (end - first), std::uint64_t{0});
}

void BinAccumulator::finish(std::vector<float>& out) const {
    out.resize(static_cast<size_t>(beams_) * window_.bins);
    finishBeams(out, 0, beams_);
}

void BinAccumulator::finishBeams(std::vector<float>& out, int first, int end) const {
    const int bins = window_.bins;
    const size_t n = static_cast<size_t>(end - first);
    // Two running sums over range, these beams at once: second differences
    // to first differences to bins, each read as a signed count of units.
    std::vector<std::uint64_t> slope(n, 0), value(n, 0);
    for (int k = 0; k < bins; ++k) {
        const std::uint64_t* row = diff_.data() + static_cast<size_t>(k) * stride_ + first;
        for (size_t b = 0; b < n; ++b) {
            slope[b] += row[b];
            value[b] += slope[b];
        }
        float* o = out.data() + static_cast<size_t>(first) * bins + k;
        for (size_t b = 0; b < n; ++b) {
            // A bin inside a return may round a few units below zero, never more.
            const std::int64_t units = std::max<std::int64_t>(0, static_cast<std::int64_t>(value[b]));
            o[b * bins] =
                static_cast<float>(static_cast<double>(units) * (1.0 / kUnitsPerEnergy));  // exact: a power of two
        }
    }
}

namespace {

// The range at a tap's centre, its spread over the tap, and the shorter of
// the spreads along columns and along rows (the trapezoid's ramp). A
// linearised range is only meaningful while it stays close to the pixel's
// own; at grazing incidence the gradient grows unbounded. So the tap's
// interval is kept within [r/2, 3r/2] of the pixel's range r.
struct TapRange {
    float range, spread, ramp;
};
[[gnu::always_inline]] inline TapRange tapRange(const float* p, float gCol, float gRow, const PixelTap& t) {
    const float shift = std::clamp(gCol * t.colCentre + gRow * t.rowCentre, -0.25f * p[0], 0.25f * p[0]);
    const float alongCols = std::abs(gCol) * t.colWidth, alongRows = std::abs(gRow) * t.rowWidth;
    const float spread = alongCols + alongRows;
    const float shrink = spread > 0.5f * p[0] ? 0.5f * p[0] / spread : 1.0f;
    return {p[0] + shift, spread * shrink, std::min(alongCols, alongRows) * shrink};
}

}  // namespace

MeanAccumulator::MeanAccumulator(int beams, int bins)
    : bins_(bins), sum_(static_cast<size_t>(beams) * bins, 0), count_(sum_.size(), 0) {}

void MeanAccumulator::add(int beam, int bin, double value) {
    const size_t i = static_cast<size_t>(beam) * bins_ + bin;
    sum_[i] += static_cast<std::int64_t>(value * kUnits + 0.5);
    ++count_[i];
}

void MeanAccumulator::finish(std::vector<float>& out) const {
    out.resize(sum_.size());
    for (size_t i = 0; i < sum_.size(); ++i)
        out[i] = count_[i] ? static_cast<float>(sum_[i] / kUnits / static_cast<double>(count_[i])) : 0.0f;
}

void MeanAccumulator::clear() {
    std::fill(sum_.begin(), sum_.end(), 0);
    std::fill(count_.begin(), count_.end(), 0);
}

void accumulateCerqueira(const render::GBuffer& g, const std::vector<PixelTap>& taps, const RangeWindow& w,
                         double alpha, MeanAccumulator& means, const Surfaces& surfaces) {
    const float* px = g.rgba.data();
    const float* grad = g.rangeGradient.data();
    const double scale = w.bins / (w.maxRange - w.minRange);
    for (const PixelTap& t : taps) {
        const float* p = px + 4 * static_cast<size_t>(t.pixel);
        if (p[3] == 0.0f) continue;
        const TapRange r =
            tapRange(p, grad[2 * static_cast<size_t>(t.pixel)], grad[2 * static_cast<size_t>(t.pixel) + 1], t);
        const double intensity = acoustics::cerqueiraIntensity(surfaces.lambertMu(p[2]), p[1], r.range, alpha);
        const double x = (r.range - w.minRange) * scale;
        if (!std::isfinite(intensity + x) || x < 0.0 || x >= w.bins) continue;
        means.add(static_cast<int>(t.beam), static_cast<int>(x), acoustics::cerqueiraSigmoid(intensity));
    }
}

SpeckleAccumulator::SpeckleAccumulator(int beams, int bins)
    : beams_(beams), bins_(bins), cells_(static_cast<size_t>(beams) * bins) {}

void SpeckleAccumulator::factors(std::vector<float>& out) const {
    out.resize(cells_.size());
    factorsBeams(out, 0, beams_);
}

void SpeckleAccumulator::factorsBeams(std::vector<float>& out, int first, int end) const {
    for (int k = 0; k < bins_; ++k)
        for (int b = first; b < end; ++b) {
            const Cell& c = cells_[static_cast<size_t>(k) * beams_ + b];
            const size_t i = static_cast<size_t>(b) * bins_ + k;
            if (c.energy == 0) {
                out[i] = 1.0f;
                continue;
            }
            const double re = c.re / kUnitsPerAmplitude, im = c.im / kUnitsPerAmplitude;
            out[i] = static_cast<float>((re * re + im * im) / (c.energy / kUnitsPerEnergy));
        }
}

void SpeckleAccumulator::clearBeams(int first, int end) {
    for (int k = 0; k < bins_; ++k) {
        Cell* row = cells_.data() + static_cast<size_t>(k) * beams_;
        std::fill(row + first, row + end, Cell{});
    }
}

namespace {

// ⌊x⌋ for |x| < 2^62, inline (std::floor is a call on the x86-64 baseline).
std::int64_t floorToInt(double x) {
    const auto t = static_cast<std::int64_t>(x);
    return t - (static_cast<double>(t) > x);
}

// One loop for both, so that a ping with speckle reads each tap once; without
// it the speckle code is not there at all.
template <bool kSpeckle, bool kWeighted>
BinningStats binTaps(const render::GBuffer& g, const PixelTap* first, const PixelTap* last, BinAccumulator& acc,
                     const Surfaces& surfaces, const SpeckleField* field, SpeckleAccumulator* speckle,
                     const float* ranges, const float* weights) {
    BinningStats stats;
    const RangeWindow& w = acc.window();
    const float* px = g.rgba.data();
    const float* grad = g.rangeGradient.data();
    const float scale = static_cast<float>(w.bins / (w.maxRange - w.minRange));
    const float binOffset = static_cast<float>(w.minRange) * scale;
    // Speckle: the sonar's rotation as a matrix, the path's phase in turns per metre.
    double rot[9] = {};
    double inverseCell = 0.0, turnsPerMetre = 0.0, cellScale = 0.0;
    if constexpr (kSpeckle) {
        const Quat& q = field->orientation;
        const Vec3 ex = q.RotateVector(Vec3(1, 0, 0)), ey = q.RotateVector(Vec3(0, 1, 0)),
                   ez = q.RotateVector(Vec3(0, 0, 1));
        const double m[9] = {ex.X(), ey.X(), ez.X(), ex.Y(), ey.Y(), ez.Y(), ex.Z(), ey.Z(), ez.Z()};
        std::copy(m, m + 9, rot);
        inverseCell = 1.0 / field->cell;
        turnsPerMetre = field->twoK / (2.0 * kPi);
        cellScale = w.bins / (w.maxRange - w.minRange);
    }
    for (const PixelTap* t = first; t != last; ++t) {
        const float* p = px + 4 * static_cast<size_t>(t->pixel);
        if (p[3] == 0.0f) continue;
        float path[4];
        if constexpr (kWeighted) {
            // The path's range in place of the rendered one; the rest is the pixel's.
            if (weights[t->pixel] == 0.0f) continue;  // a path that does not exist for this pixel
            path[0] = ranges[t->pixel];
            std::copy(p + 1, p + 4, path + 1);
            p = path;
        }
        const float gCol = grad[2 * static_cast<size_t>(t->pixel)];
        const float gRow = grad[2 * static_cast<size_t>(t->pixel) + 1];
        const auto [range, spread, ramp] = tapRange(p, gCol, gRow, *t);
        double patch = surfaces.patchEnergy(p[2], p[1], t->solidAngle);
        if constexpr (kWeighted) patch *= weights[t->pixel];
        const float energy = static_cast<float>(patch);
        // NaN or infinity in any input poisons this sum.
        if (!std::isfinite(range + spread + energy)) {
            ++stats.rejected;
            continue;
        }
        const float x0 = (range - 0.5f * spread) * scale - binOffset;
        const float x1 = (range + 0.5f * spread) * scale - binOffset;
        if (x1 < 0.0f || x0 >= w.bins) continue;
        ++stats.hits;
        acc.addTrapezoidUnits(static_cast<int>(t->beam), x0, x1, ramp * scale, energy);
        if constexpr (kSpeckle) {
            const double x = (range - w.minRange) * cellScale;
            if (!(patch > 0.0) || x < 0.0 || x >= w.bins) continue;
            // The scatterer: the world cell the tap's centre lies in, found in
            // double so that coordinates of 1e7 m keep millimetres.
            const float* d = field->directions->data() + 3 * static_cast<size_t>(t->pixel);
            const double r = range;
            const double wx = field->position.X() + r * (rot[0] * d[0] + rot[1] * d[1] + rot[2] * d[2]);
            const double wy = field->position.Y() + r * (rot[3] * d[0] + rot[4] * d[1] + rot[5] * d[2]);
            const double wz = field->position.Z() + r * (rot[6] * d[0] + rot[7] * d[1] + rot[8] * d[2]);
            const acoustics::ScattererDraw s = acoustics::drawScatterer(
                field->seed, floorToInt(wx * inverseCell), floorToInt(wy * inverseCell), floorToInt(wz * inverseCell));
            const acoustics::Phasor a = acoustics::scattererPhasor(s, patch, turnsPerMetre * r);
            speckle->add(static_cast<int>(t->beam), static_cast<int>(x), a.re, a.im, patch);
        }
    }
    return stats;
}

}  // namespace

BinningStats accumulate(const render::GBuffer& g, const PixelTap* first, const PixelTap* last, BinAccumulator& acc,
                        const Surfaces& surfaces, const SpeckleField* field, SpeckleAccumulator* speckle) {
    if (field && speckle) return binTaps<true, false>(g, first, last, acc, surfaces, field, speckle, nullptr, nullptr);
    return binTaps<false, false>(g, first, last, acc, surfaces, nullptr, nullptr, nullptr, nullptr);
}

BinningStats accumulatePath(const render::GBuffer& g, const float* ranges, const float* weights, const PixelTap* first,
                            const PixelTap* last, BinAccumulator& acc, const Surfaces& surfaces) {
    return binTaps<false, true>(g, first, last, acc, surfaces, nullptr, nullptr, ranges, weights);
}

BinningStats accumulate(const render::GBuffer& g, const std::vector<PixelTap>& taps, BinAccumulator& acc,
                        const Surfaces& surfaces) {
    return accumulate(g, taps.data(), taps.data() + taps.size(), acc, surfaces, nullptr, nullptr);
}

}  // namespace sonarsim::sonar
