// The one internal frame type every sonar kind produces and every output
// encodes. It mirrors marine_acoustic_msgs' ProjectedSonarImage and PingInfo.
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/pose.hpp"

namespace sonarsim::sonar {

// A beam's first return (sonar/first_returns.hpp); all 0 where there is none.
struct BeamReturn {
    float range = 0.0f;       // m, along the beam
    float intensity = 0.0f;   // echo energy of its first bin, as data
    float confidence = 0.0f;  // 0..1

    bool operator==(const BeamReturn& o) const {
        return range == o.range && intensity == o.intensity && confidence == o.confidence;
    }
};

struct SonarFrame {
    std::uint64_t pingNumber = 0;
    double timestamp = 0.0;                // s, simulation time of transmission
    Pose sonarPose;                        // sonar frame (FLU) in the world (ENU)
    double soundSpeed = 0.0;               // m/s
    double frequency = 0.0;                // Hz, carrier
    double beamWidth = 0.0;                // rad, horizontal width of each beam
    double aperture = 0.0;                 // rad, vertical (true-elevation) aperture
    double binLength = 0.0;                // m, range extent of each bin
    std::vector<float> beamAzimuths;       // rad, centre of each beam, positive to starboard
    float beamElevation = 0.0f;            // rad, every beam's axis above the sonar's x–y plane (an SSS's: −tilt)
    std::vector<float> binRanges;          // m, centre of each bin
    std::vector<float> data;               // beams × bins, beam-major: data[beam * bins + bin]
    std::vector<BeamReturn> firstReturns;  // one per beam, or none (a kind that reports none)
    // m, per beam, the first return's depth below the sonar (along its −z):
    // a kind whose beams lie in a known plane (an MBES) knows it; empty otherwise.
    std::vector<float> bottomDepths;

    std::size_t beams() const { return beamAzimuths.size(); }
    std::size_t bins() const { return binRanges.size(); }
};

}  // namespace sonarsim::sonar
