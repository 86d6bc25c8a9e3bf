// A side-scan sonar: its two channels rendered one after the other on one
// beam's pipeline at the vehicle pose of the ping, and put in one frame.
#pragma once

#include "sonar/fls/fls_model.hpp"
#include "sonar/sonar_model.hpp"
#include "sonar/sss/sss_config.hpp"

namespace sonarsim::sonar {

class SssModel final : public SonarModel {
public:
    SssModel(const SonarSpec& spec, const RenderResources& resources);
    // Both channels render and bin here, on the GL thread (the second reuses
    // the first's G-buffers); only the frame is handed on. Their stage times add up.
    Finish render(const Pose& sonarPose, double stamp) override;
    void configure(const SonarSpec& spec, bool restartScan) override;

private:
    FlsModel channel_;  // one channel's beam; a side-scan reports no first returns
    SssConfig config_;
};

}  // namespace sonarsim::sonar
