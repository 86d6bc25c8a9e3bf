// Draws a frame as a fan (polar) image for people to look at.
#pragma once

#include <filesystem>

#include "sonar/sonar_frame.hpp"

namespace sonarsim::output {

struct FanImageStyle {
    int rangePixels = 600;         // pixels from the apex to max range
    double dynamicRangeDb = 50.0;  // shown below the frame's peak
};

// Writes a PNG: forward is up, starboard right, the apex at the sonar.
// Intensity is shown in dB relative to the frame's peak.
void writeFanImage(const sonar::SonarFrame& frame, const std::filesystem::path& file, const FanImageStyle& style = {});

}  // namespace sonarsim::output
