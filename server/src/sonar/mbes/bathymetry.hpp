// The soundings of a multibeam echo sounder's ping: per beam, where the
// bottom is and how far to trust it (docs/mbes.md). Pure.
//
// A beam's bottom echo is found as the first return (sonar/bottom_detector.hpp):
// the first bin at half the beam's peak, 10 dB or more above its median.
// Its range is then the echo's amplitude centroid, the energy-weighted mean
// range of its run of bins at half the peak or more ("amplitude detection",
// as real MBES do away from the outer beams: Lurton, An Introduction to
// Underwater Acoustics, 2nd ed., Springer 2010, its chapter on bathymetry sonars). A beam's footprint on
// the seabed spans the ranges its width covers, so the first bin at half
// the peak lies at the footprint's near edge; the centroid lies at its
// centre, which the beam's centre angle points at.
//
// Quality follows Lurton & Augustin's quality factor QF = log10(R / σR)
// (IEEE J. Oceanic Eng. 35(4), 2010): σR is the echo's spread about the
// centroid (its energy-weighted standard deviation, with a bin's own
// δ/√12 added in quadrature). A short echo (near nadir) is sharp, a long
// one (at grazing incidence) is not. quality = confidence ·
// clamp((QF − 1) / 1.5, 0, 1): 0 at σR = R / 10, 1 from σR = R / 316.
// An echo whose run reaches the last bin is cut off by the range window:
// its centroid is short, so its quality is 0.
#pragma once

#include <vector>

#include "sonar/bottom_detector.hpp"
#include "sonar/sonar_frame.hpp"

namespace sonarsim::sonar {

struct Sounding {
    float range = 0.0f;      // m, along the beam: the echo's centroid
    float depth = 0.0f;      // m below the sonar: range · cos(across-track angle)
    float across = 0.0f;     // m to starboard: range · sin(across-track angle)
    float intensity = 0.0f;  // the echo's peak energy, as data
    float quality = 0.0f;    // 0..1; 0: no bottom found
};

// One per beam of `frame`, whose beam azimuths are the across-track angles
// from nadir (+ starboard); all 0 for a beam with no bottom.
std::vector<Sounding> soundings(const SonarFrame& frame, const BottomDetectorSettings& settings = {});

}  // namespace sonarsim::sonar
