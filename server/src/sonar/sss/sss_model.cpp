#include "sonar/sss/sss_model.hpp"

#include "sonar/sss/sss_kind.hpp"

namespace sonarsim::sonar {

SssModel::SssModel(const SonarSpec& spec, const RenderResources& resources)
    : channel_(spec, resources, false), config_(sssConfig(spec)) {}

SonarModel::Finish SssModel::render(const Pose& sonarPose, double stamp) {
    StageTimings both;
    const auto channel = [&](const Pose& pose) {
        StageTimings t;
        SonarFrame line = channel_.render(pose, stamp)(t);
        both += t;
        return line;
    };
    auto frame = std::make_shared<SonarFrame>(sideScanPing(config_, sonarPose, channel));
    return [frame, both](StageTimings& t) {
        t = both;
        return std::move(*frame);
    };
}

void SssModel::configure(const SonarSpec& spec, bool restartScan) {
    const SssConfig next = sssConfig(spec);
    channel_.configure(spec, restartScan);
    config_ = next;
}

}  // namespace sonarsim::sonar
