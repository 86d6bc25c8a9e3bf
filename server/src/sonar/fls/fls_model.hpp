// A forward-looking sonar: one fan of beams, rendered at the sonar pose,
// each frame with its beams' first returns (sonar/first_returns.hpp).
#pragma once

#include "sonar/sonar_model.hpp"

namespace sonarsim::sonar {

class FlsModel final : public SonarModel {
public:
    // `firstReturns`: find each beam's (a device head's beam, whose head reports its own, does not).
    FlsModel(const SonarSpec& spec, const RenderResources& resources, bool firstReturns = true);
    Finish render(const Pose& sonarPose, double stamp) override;
    void configure(const SonarSpec& spec, bool restartScan) override;

private:
    RenderResources resources_;
    bool firstReturns_;
    FlsConfig config_;
    std::unique_ptr<FlsPipeline> pipeline_;
};

}  // namespace sonarsim::sonar
