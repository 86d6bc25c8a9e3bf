// A multibeam echo sounder (MBES) for bathymetry: one fan of beams across
// the track, centred on nadir, narrow along it.
//
// Geometry: the sonar frame (its mount) is FLU, x along-track. The fan is an
// FLS fan rendered from that frame pitched down a quarter turn (fanPose), so
// that the fan's x axis points to nadir and its azimuths, + starboard, are
// the across-track angles from nadir. Frames are given in the fan's frame
// (sonar_pose is fanPose), so that every reader of an FLS frame (the fan
// image, first returns) reads an MBES frame right. Each frame carries the
// water column (beams × bins) and, per beam, its sounding (bathymetry.hpp)
// as its first return and bottom depth.
#pragma once

#include "sonar/fls/fls_model.hpp"
#include "sonar/sonar_model.hpp"

namespace sonarsim::sonar {

// The sonar frame pitched down 90° about its y axis (FLU: positive pitch points x down).
Pose fanPose(const Pose& sonarPose);

class MbesModel final : public SonarModel {
public:
    MbesModel(const SonarSpec& spec, const RenderResources& resources);
    Finish render(const Pose& sonarPose, double stamp) override;
    void configure(const SonarSpec& spec, bool restartScan) override;

private:
    FlsModel fan_;
};

}  // namespace sonarsim::sonar
