// A forward-looking sonar: one fan of beams, rendered at the sonar pose.
#pragma once

#include "sonar/sonar_model.hpp"

namespace sonarsim::sonar {

class FlsModel final : public SonarModel {
public:
    FlsModel(const SonarSpec& spec, const RenderResources& resources);
    Finish render(const Pose& sonarPose, double stamp) override;
    void configure(const SonarSpec& spec, bool restartScan) override;

private:
    RenderResources resources_;
    FlsConfig config_;
    std::unique_ptr<FlsPipeline> pipeline_;
};

}  // namespace sonarsim::sonar
