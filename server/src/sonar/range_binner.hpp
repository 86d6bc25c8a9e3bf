// Accumulates G-buffer pixels into beam × bin energy.
//
// Each tap (the part of a pixel in one beam and inside the aperture) spreads
// its energy over the range interval that part covers, taken from the
// pixel's range and range gradient, and splits it between the bins by
// overlap. Range is linear across the tap, so its distribution is that of
// a·s + b·t for s, t uniform over the tap's two sides: a trapezoid, flat
// over |a − b| and ramped over min(a, b) at each end. Spreading it evenly
// over a + b instead errs by up to ±15 % a bin on a flat seabed at the edge
// of a view (reports/accuracy.md). Energy is summed, never averaged, so a bigger target returns
// more; and no bin is left empty just because no pixel centre fell into it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "acoustics/backscatter.hpp"
#include "acoustics/material.hpp"
#include "geometry/pose.hpp"
#include "render/view_spec.hpp"
#include "sonar/beam_lut.hpp"

namespace sonarsim::sonar {

struct RangeWindow {
    double minRange;
    double maxRange;
    int bins;
};

// Beam × bin energy as fixed-point second differences along range. A tap's
// range density is piecewise linear (a box or a trapezoid), so its share of
// each bin is a quadratic B-spline of its knots: each knot adds three terms
// to the second differences of the bins, whatever the tap's width, and two
// running sums in finish() give the bins. Integer sums are exact and
// independent of their order, so frames stay byte-identical however the
// work is ordered or split. One unit is 2^-56 of energy: per-tap energies
// (≥ 1e-12) keep at least 5 significant digits.
//
// The terms of one tap are rounded so that they cancel exactly past its
// last knot (their sum and first moment are zero): a bin beyond a return is
// exactly 0, not a rounding residue. The differences are summed modulo 2^64
// (the knots' terms may be far larger than the energy they carry, and cancel);
// the bins themselves, at most the whole sphere's 4π sr at unit reflectivity,
// stay far below 2^63. Storage is bin-major: neighbouring taps of a pixel row
// are neighbouring beams at about the same range, and share cache lines.
class BinAccumulator {
public:
    BinAccumulator(int beams, const RangeWindow& window);

    // Adds `energy` spread uniformly over [lo, hi] m to one beam; what falls
    // outside the window is dropped.
    void add(int beam, double lo, double hi, double energy);
    // Same, in bin units from min_range.
    void addBinUnits(int beam, float x0, float x1, float energy);
    // Adds `energy` with a trapezoidal density over [x0, x1] bin units, ramped
    // up over its first `ramp` units and down over its last (ramp ≤ half the
    // width). Inline: the binner's hot path, with no branch that the data
    // decides but for the rare taps at the window's ends.
    [[gnu::always_inline]] void addTrapezoidUnits(int beam, float x0, float x1, float ramp, float energy) {
        const float w = x1 - x0;
        if (!(x0 >= 0.0f) || !(x1 < float(window_.bins))) return addTrapezoidAtEdge(beam, x0, x1, ramp, energy);
        // A ramp under a thousandth of the width moves less than that: a box
        // then. A ramp is at most half the width, which rounding can break.
        if (!(ramp >= 1e-3f * w)) return addBinUnits(beam, x0, x1, energy);
        const double r = std::min(ramp, 0.5f * w), width = w;
        // Knots as offsets from the first one's bin, exact in double, so that
        // the ramps' terms, which cancel, do not lose the plateau.
        const int base = static_cast<int>(x0);
        const double u0 = double(x0) - base;
        // The density rises at slope s to the plateau energy / (w − r). A
        // point (w = 0: s is not finite) or a huge energy density has no such terms.
        const double s = double(energy) / ((width - r) * r) * kUnitsPerEnergy;
        if (!(s < kMaxSlopeUnits)) return addTrapezoidAtEdge(beam, x0, x1, ramp, energy);
        const std::int64_t slope = static_cast<std::int64_t>(s + 0.5);
        // Locals: a store through a uint64_t* may alias the size_t members.
        const size_t stride = stride_;
        std::uint64_t* d = diff_.data() + static_cast<size_t>(base) * stride + beam;
        const double knots[4] = {u0, u0 + r, u0 + width - r, u0 + width};
        // Σ term · index over the tap, modulo 2^64, which must come to 0: per
        // knot, ±(slope · (j + 1) + t2 − t0).
        std::int64_t knotSum = 0, ends = 0;
        std::uint64_t* last1 = nullptr;
        std::uint64_t* last2 = nullptr;
        for (int i = 0; i < 4; ++i) {
            const std::int64_t sign = i == 0 || i == 3 ? 1 : -1;
            const int j = static_cast<int>(knots[i]);
            const double f = knots[i] - j, g = 1.0 - f;
            // A ramp starting at j + f covers (1 − f)²/2 of bin j, then 1 − f + ½ + m of bin j + 1 + m.
            const std::int64_t t0 = static_cast<std::int64_t>(s * 0.5 * g * g + 0.5);
            const std::int64_t t2 = static_cast<std::int64_t>(s * 0.5 * f * f + 0.5);
            const std::int64_t t1 = slope - t0 - t2;
            std::uint64_t* p = d + static_cast<size_t>(j) * stride;
            p[0] += std::uint64_t(sign * t0);
            p[stride] += std::uint64_t(sign * t1);
            p[2 * stride] += std::uint64_t(sign * t2);
            knotSum += sign * (j + 1);
            ends += sign * (t2 - t0);
            last1 = p + stride;
            last2 = p + 2 * stride;
        }
        const std::uint64_t moment = std::uint64_t(slope) * std::uint64_t(knotSum) + std::uint64_t(ends);
        // Rounding left the moment a few units off zero: the last knot's two
        // outer terms take it, which keeps their sum.
        *last2 -= moment;
        *last1 += moment;
    }

    // Writes beams × bins (beam-major) energies to `out`.
    void finish(std::vector<float>& out) const;
    // The same for beams [first, end) of an `out` already beams × bins long,
    // so that workers that own those beams can each finish theirs.
    void finishBeams(std::vector<float>& out, int first, int end) const;
    // Zeroes beams [first, end), which a worker that owns them does before a ping.
    void clearBeams(int first, int end);

    const RangeWindow& window() const { return window_; }

private:
    static constexpr double kUnitsPerEnergy = 72057594037927936.0;  // 2^56
    // A knot's terms must fit an int64 before they are summed modulo 2^64.
    static constexpr double kMaxSlopeUnits = 0x1p62;
    // Energies are never negative, so adding ½ and truncating rounds them.
    static std::int64_t units(double energy) { return static_cast<std::int64_t>(energy * kUnitsPerEnergy + 0.5); }
    std::uint64_t* cell(int bin, int beam) { return diff_.data() + static_cast<size_t>(bin) * stride_ + beam; }
    // One bin's energy as three second-difference terms.
    void addToBin(int beam, int bin, std::int64_t u) {
        std::uint64_t* p = cell(bin, beam);
        p[0] += std::uint64_t(u);
        p[stride_] -= 2 * std::uint64_t(u);
        p[2 * stride_] += std::uint64_t(u);
    }
    // The rare taps: those that cross the window's ends, and those whose
    // knots' terms would not fit: points and narrow ramps are boxes, the
    // others take the trapezoid's exact share of each bin, bin by bin.
    void addTrapezoidAtEdge(int beam, float x0, float x1, float ramp, float energy);
    void addTrapezoidByBins(int beam, double x0, double x1, double ramp, double energy);

    RangeWindow window_;
    int beams_;
    size_t stride_;                    // beams: one bin's row
    std::vector<std::uint64_t> diff_;  // (bins + 3) × beams
};

// Per beam × bin: the coherent sum of the scatterers' complex amplitudes
// and their summed energy, from which speckle is the factor
// |Σ √E_t g_t e^{iφ_t}|² / Σ E_t (MODEL.md, "Speckle"). Fixed point like
// BinAccumulator, so the factors do not depend on how the work was shared.
class SpeckleAccumulator {
public:
    SpeckleAccumulator(int beams, int bins);
    void add(int beam, int bin, double re, double im, double energy) {
        Cell& c = cells_[static_cast<size_t>(bin) * beams_ + beam];
        c.re += rounded(re * kUnitsPerAmplitude);
        c.im += rounded(im * kUnitsPerAmplitude);
        c.energy += static_cast<std::int64_t>(energy * kUnitsPerEnergy + 0.5);
    }
    // Writes each cell's factor to `out` (beam-major); 1 where nothing was summed.
    void factors(std::vector<float>& out) const;
    // The same for beams [first, end) of an `out` already beams × bins long.
    void factorsBeams(std::vector<float>& out, int first, int end) const;
    void clearBeams(int first, int end);

private:
    static constexpr double kUnitsPerAmplitude = 4294967296.0;      // 2^32; |√E g| < 64
    static constexpr double kUnitsPerEnergy = 72057594037927936.0;  // 2^56, as BinAccumulator
    static std::int64_t rounded(double x) { return static_cast<std::int64_t>(x + (x >= 0.0 ? 0.5 : -0.5)); }
    struct Cell {
        std::int64_t re = 0, im = 0, energy = 0;
    };
    int beams_, bins_;
    std::vector<Cell> cells_;  // bin-major, as BinAccumulator's
};

// What speckle needs of a ping: where each pixel looks (unit vectors in the
// sonar frame, per view pixel) and where the sonar is, so that each tap's
// scatterer is found in world coordinates.
struct SpeckleField {
    const std::vector<float>* directions;  // 3 per pixel, sonar frame (FLU)
    Vec3 position;                         // sonar in the world, m (double: UTM-size coordinates)
    Quat orientation;
    double cell;  // m
    double twoK;  // rad per metre of range
    std::uint64_t seed;
};

struct BinningStats {
    std::uint64_t hits = 0;      // taps with a surface in the window
    std::uint64_t rejected = 0;  // taps whose G-buffer values were not finite
};

// How a pixel's surface returns sound: the G-buffer's surface index into
// `laws`; with no laws, the G-buffer holds a Lambert μ itself.
struct Surfaces {
    const std::vector<acoustics::SurfaceLaw>* laws = nullptr;
    // Inline: called for every tap. A surface index the scene never gave is
    // no surface: NaN, which the binner rejects.
    double patchEnergy(float surface, double cosIncidence, double solidAngle) const {
        if (!laws) return acoustics::lambertPatchIntensity(surface, cosIncidence, solidAngle);
        const auto i = static_cast<std::size_t>(surface);
        if (!(surface >= 0.0f) || i >= laws->size()) return std::numeric_limits<double>::quiet_NaN();
        return (*laws)[i].patchEnergy(cosIncidence, solidAngle);
    }
    // The surface's Lambert μ (the Cerqueira simulator's "reflectance"); NaN for an index the scene never gave.
    double lambertMu(float surface) const {
        if (!laws) return surface;
        const auto i = static_cast<std::size_t>(surface);
        if (!(surface >= 0.0f) || i >= laws->size()) return std::numeric_limits<double>::quiet_NaN();
        return (*laws)[i].lambertMu();
    }
};

// Cerqueira et al.'s bins (acoustics/cerqueira.hpp): per beam × bin, the sum
// of the sigmoid of each tap's intensity over the taps whose centre range
// falls in it, and their count; finish() writes the mean (0 where none
// fell). Fixed point, as BinAccumulator.
class MeanAccumulator {
public:
    MeanAccumulator(int beams, int bins);
    void add(int beam, int bin, double value);  // value in [0, 1]
    void finish(std::vector<float>& out) const;
    void clear();

private:
    static constexpr double kUnits = 1099511627776.0;  // 2^40
    int bins_;
    std::vector<std::int64_t> sum_, count_;
};

// Adds `gbuffer`'s energy, as seen through taps [first, last) of `taps`, to
// `bins`; with `speckle`, each tap's scatterer to the cell of its centre range too.
BinningStats accumulate(const render::GBuffer& gbuffer, const std::vector<PixelTap>& taps, BinAccumulator& bins,
                        const Surfaces& surfaces = {});
BinningStats accumulate(const render::GBuffer& gbuffer, const PixelTap* first, const PixelTap* last,
                        BinAccumulator& bins, const Surfaces& surfaces, const SpeckleField* field,
                        SpeckleAccumulator* speckle);
// The same along another path than the rendered one (multipath): each
// pixel's echo at `ranges[pixel]` with `weights[pixel]` of its energy, the
// rest as rendered; a weight of 0 skips the pixel. No speckle cells.
BinningStats accumulatePath(const render::GBuffer& gbuffer, const float* ranges, const float* weights,
                            const PixelTap* first, const PixelTap* last, BinAccumulator& bins,
                            const Surfaces& surfaces);
// Adds each tap's sigmoid of the Cerqueira simulator's intensity (α in Np/m) to the cell of its centre range.
void accumulateCerqueira(const render::GBuffer& gbuffer, const std::vector<PixelTap>& taps, const RangeWindow& window,
                         double alphaNepersPerMetre, MeanAccumulator& means, const Surfaces& surfaces = {});

}  // namespace sonarsim::sonar
