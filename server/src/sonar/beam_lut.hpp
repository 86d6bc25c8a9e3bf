// Which beam each pixel of a view belongs to, and how much it weighs.
//
// A pixel belongs to the beam whose azimuth span contains its bearing. Its
// weight is the solid angle it subtends, Δu·Δv / (1 + u² + v²)^{3/2} for
// image-plane coordinates (u, v) at unit focal length, so that energy does
// not depend on how the field was split into views or pixels.
//
// Pixels are not points: one that straddles a beam edge is split between the
// two beams, and one that straddles the edge of the vertical aperture keeps
// only its part inside, each in proportion to the angle it spans on either
// side (true azimuth and true elevation). Without this, beams alternately
// get 2 and 3 columns and the image shows radial stripes; and the aperture
// edge is a staircase.
#pragma once

#include <cstdint>
#include <vector>

#include "render/view_spec.hpp"
#include "sonar/fls_config.hpp"

namespace sonarsim::sonar {

struct PixelTap {
    std::uint32_t pixel;  // index into the view's G-buffer (row-major, bottom row first)
    std::uint32_t beam;
    float solidAngle;     // sr, the part of the pixel that falls in this beam
};

struct PixelRay {
    double azimuth;    // rad, positive to starboard, through the pixel centre
    double elevation;  // rad, true elevation, through the pixel centre
    double solidAngle; // sr
    double azimuthLo, azimuthHi;      // bearings of the pixel's left and right edges
    double elevationLo, elevationHi;  // true elevations of its bottom and top edges (at the centre column)
};

// The ray through the centre of pixel (col, row) of `view`, and its extent.
PixelRay pixelRay(const render::ViewSpec& view, int col, int row);

// The taps of every pixel of `view` that falls, wholly or partly, inside the
// sonar's field; a pixel straddling a beam edge gives one tap per beam.
std::vector<PixelTap> buildBeamLut(const render::ViewSpec& view, const FlsConfig& config);

}  // namespace sonarsim::sonar
