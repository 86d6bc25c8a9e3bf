// A mechanical scanning imaging sonar: one beam, rendered where the head
// points at each ping (its ScanSchedule), at the vehicle pose of that ping.
#pragma once

#include "sonar/fls/fls_model.hpp"
#include "sonar/msis/scan_schedule.hpp"
#include "sonar/sonar_model.hpp"

namespace sonarsim::sonar {

class MsisModel final : public SonarModel {
public:
    MsisModel(const SonarSpec& spec, const RenderResources& resources);
    // The frame's sonarPose is the mount's; its beam azimuth is the head angle on it.
    Finish render(const Pose& sonarPose, double stamp) override;
    // Only the head's angles come from the schedule (the ping rate is
    // SonarSpec::pingRate of the spec in force), so a change other than a
    // restart keeps the head where it is.
    void configure(const SonarSpec& spec, bool restartScan) override;

private:
    FlsModel beam_;
    ScanSchedule scan_;
};

}  // namespace sonarsim::sonar
