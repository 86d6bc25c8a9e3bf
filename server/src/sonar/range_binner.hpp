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

struct BinningStats {
    std::uint64_t hits = 0;      // pixels with a surface in the window
    std::uint64_t rejected = 0;  // pixels whose G-buffer values were not finite
};

// Adds `gbuffer`'s energy to `data` (beams × bins, beam-major).
BinningStats accumulate(const render::GBuffer& gbuffer, const std::vector<PixelTap>& taps,
                        const RangeWindow& window, std::vector<float>& data);

// Adds `energy` spread over [lo, hi] (m) to the bins of one beam.
void spreadOverBins(double lo, double hi, double energy, const RangeWindow& window, float* beamBins);

}  // namespace sonarsim::sonar
