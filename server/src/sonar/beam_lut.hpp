// Which beam each pixel of a view belongs to, and how much it weighs.
//
// A pixel belongs to the beam whose azimuth span contains its bearing. Its
// weight is the solid angle it subtends, Δu·Δv / (1 + u² + v²)^{3/2} for
// image-plane coordinates (u, v) at unit focal length, so that energy does
// not depend on how the field was split into views or pixels; with the
// beam pattern on, times the two-way vertical pattern at its elevation
// (FlsConfig::verticalWeight), over the wider field it is rendered in.
//
// Pixels are not points. One that straddles a beam edge is split between the
// two beams, and one that straddles the edge of the vertical aperture keeps
// only its part inside; each tap records which part of the pixel it is, so
// that the binner can take that part's own range from the range gradient.
// Without this, beams alternately get 2 and 3 columns (radial stripes), the
// aperture edge is a staircase, and at grazing incidence the returns at the
// aperture edges smear by a whole pixel's range spread.
#pragma once

#include <cstdint>
#include <vector>

#include "render/view_spec.hpp"
#include "sonar/fls_config.hpp"

namespace sonarsim::sonar {

// The part of a pixel that falls in one beam and inside the aperture. The
// offsets and widths are in pixel units, relative to the pixel centre.
struct PixelTap {
    std::uint32_t pixel;  // index into the view's G-buffer (row-major, bottom row first)
    std::uint32_t beam;
    float solidAngle;  // sr, of this part
    float colCentre, colWidth;
    float rowCentre, rowWidth;
};

struct PixelRay {
    double azimuth;     // rad, positive to starboard, through the pixel centre
    double elevation;   // rad, true elevation, through the pixel centre
    double solidAngle;  // sr
    double u, w;        // image-plane coordinates of the centre at unit focal length
    double du, dw;      // pixel size in the image plane
};

// The ray through the centre of pixel (col, row) of `view`.
PixelRay pixelRay(const render::ViewSpec& view, int col, int row);

// The taps of every pixel of `view` that falls, wholly or partly, inside the
// sonar's field; a pixel straddling a beam edge gives one tap per beam.
std::vector<PixelTap> buildBeamLut(const render::ViewSpec& view, const FlsConfig& config);

}  // namespace sonarsim::sonar
