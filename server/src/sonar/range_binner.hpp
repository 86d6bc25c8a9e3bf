// Accumulates G-buffer pixels into beam × bin energy.
//
// Each tap (the part of a pixel in one beam and inside the aperture) spreads
// its energy uniformly over the range interval that part covers, taken from
// the pixel's range and range gradient, and splits it between the bins by
// overlap. Energy is summed, never averaged, so a bigger target returns
// more; and no bin is left empty just because no pixel centre fell into it.
#pragma once

#include <cstdint>
#include <vector>

#include "render/view_spec.hpp"
#include "sonar/beam_lut.hpp"

namespace sonarsim::sonar {

struct RangeWindow {
    double minRange;
    double maxRange;
    int bins;
};

// Beam × bin energy as fixed-point differences along range. A return that
// spans n bins costs four integer additions, not n; integer sums are exact
// and independent of their order, so frames stay byte-identical however
// the work is ordered or split. One unit is 2^-56: per-tap energies (≥ 1e-12) keep at least
// 5 significant digits, and the largest possible bin, the whole sphere of
// 4π sr at unit reflectivity, stays 10× below the int64 limit.
class BinAccumulator {
public:
    BinAccumulator(int beams, const RangeWindow& window);

    // Adds `energy` spread uniformly over [lo, hi] m to one beam; what falls
    // outside the window is dropped.
    void add(int beam, double lo, double hi, double energy);
    // Same, in bin units from min_range: the hot path, inlined into the binner.
    [[gnu::always_inline]] inline void addBinUnits(int beam, float x0, float x1, float energy);

    // Writes beams × bins (beam-major) energies to `out`.
    void finish(std::vector<float>& out) const;
    void clear();

    const RangeWindow& window() const { return window_; }

private:
    RangeWindow window_;
    int beams_;
    std::vector<std::int64_t> diff_;  // beams × (bins + 1)
};

struct BinningStats {
    std::uint64_t hits = 0;      // taps with a surface in the window
    std::uint64_t rejected = 0;  // taps whose G-buffer values were not finite
};

// Adds `gbuffer`'s energy, as seen through `taps`, to `bins`.
BinningStats accumulate(const render::GBuffer& gbuffer, const std::vector<PixelTap>& taps, BinAccumulator& bins);

}  // namespace sonarsim::sonar
