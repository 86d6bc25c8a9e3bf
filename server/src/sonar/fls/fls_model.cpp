#include "sonar/fls/fls_model.hpp"

#include "sonar/first_returns.hpp"

namespace sonarsim::sonar {

FlsModel::FlsModel(const SonarSpec& spec, const RenderResources& resources, bool firstReturns)
    : resources_(resources),
      firstReturns_(firstReturns),
      config_(spec.fls),
      pipeline_(std::make_unique<FlsPipeline>(resources.context, resources.scene, resources.shaderDir, spec.fls)) {}

SonarModel::Finish FlsModel::render(const Pose& sonarPose, double stamp) {
    const FlsPipeline::Rendered rendered = pipeline_->render(sonarPose, stamp);
    return [rendered, pipeline = pipeline_.get(), returns = firstReturns_](StageTimings& t) {
        SonarFrame frame = pipeline->bin(rendered, &t);
        if (returns) frame.firstReturns = firstReturns(frame);
        return frame;
    };
}

void FlsModel::configure(const SonarSpec& spec, bool) {
    if (sameGeometry(spec.fls, config_))
        pipeline_->retune(spec.fls);
    else  // the old pipeline stays until the new one exists
        pipeline_ = std::make_unique<FlsPipeline>(resources_.context, resources_.scene, resources_.shaderDir, spec.fls);
    config_ = spec.fls;
}

}  // namespace sonarsim::sonar
