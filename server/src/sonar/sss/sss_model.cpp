#include "sonar/sss/sss_model.hpp"

namespace sonarsim::sonar {

SssModel::SssModel(const SonarSpec& spec, const RenderResources& resources)
    : resources_(resources),
      spec_(spec),
      pipeline_(std::make_unique<FlsPipeline>(resources.context, resources.scene, resources.shaderDir, spec.fls)) {}

SonarModel::Finish SssModel::render(const Pose& sonarPose, double stamp) {
    StageTimings both;
    const auto channel = [&](const Pose& pose) {
        StageTimings t;
        SonarFrame line = pipeline_->ping(pose, stamp, &t);
        both += t;
        return line;
    };
    auto frame = std::make_shared<SonarFrame>(sideScanPing(spec_.sss.value(), sonarPose, channel));
    return [frame, both](StageTimings& t) {
        t = both;
        return std::move(*frame);
    };
}

void SssModel::configure(const SonarSpec& spec, bool) {
    if (sameGeometry(spec.fls, spec_.fls))
        pipeline_->retune(spec.fls);
    else
        pipeline_ = std::make_unique<FlsPipeline>(resources_.context, resources_.scene, resources_.shaderDir, spec.fls);
    spec_ = spec;
}

}  // namespace sonarsim::sonar
