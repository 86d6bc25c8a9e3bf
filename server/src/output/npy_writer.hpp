// Writes a frame's data as a NumPy .npy file (format 1.0, little-endian
// float32, shape (beams, bins), C order), plus its metadata as JSON.
#pragma once

#include <filesystem>

#include "sonar/sonar_frame.hpp"

namespace sonarsim::output {

void writeNpy(const sonar::SonarFrame& frame, const std::filesystem::path& file);

// PATH.json beside PATH.npy: ping number, timestamp, pose, sound speed,
// beam azimuths and bin ranges, in SI units.
void writeMetadataJson(const sonar::SonarFrame& frame, const std::filesystem::path& file);

}  // namespace sonarsim::output
