// A side-scan sonar: its two channels rendered one after the other on one
// pipeline at the vehicle pose of the ping, and put in one frame.
#pragma once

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
    RenderResources resources_;
    SonarSpec spec_;
    std::unique_ptr<FlsPipeline> pipeline_;
};

}  // namespace sonarsim::sonar
