// The sonar kinds, by the config that makes each (sonar/sonar_spec.hpp): the one place that picks one.
#include "sonar/fls/fls_model.hpp"
#include "sonar/msis/msis_model.hpp"
#include "sonar/sonar_model.hpp"
#include "sonar/sss/sss_model.hpp"

namespace sonarsim::sonar {

std::unique_ptr<SonarModel> makeSonarModel(const SonarSpec& spec, const RenderResources& resources) {
    if (spec.msis) return std::make_unique<MsisModel>(spec, resources);
    if (spec.sss) return std::make_unique<SssModel>(spec, resources);
    return std::make_unique<FlsModel>(spec, resources);
}

}  // namespace sonarsim::sonar
