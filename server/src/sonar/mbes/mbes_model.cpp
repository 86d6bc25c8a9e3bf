#include "sonar/mbes/mbes_model.hpp"

#include "sonar/mbes/bathymetry.hpp"

namespace sonarsim::sonar {

Pose fanPose(const Pose& sonarPose) { return sonarPose * Pose(0, 0, 0, 0, kPi / 2.0, 0); }

MbesModel::MbesModel(const SonarSpec& spec, const RenderResources& resources) : fan_(spec, resources, false) {}

SonarModel::Finish MbesModel::render(const Pose& sonarPose, double stamp) {
    Finish fan = fan_.render(fanPose(sonarPose), stamp);
    return [fan = std::move(fan)](StageTimings& t) {
        SonarFrame frame = fan(t);
        const std::vector<Sounding> found = soundings(frame);
        frame.firstReturns.resize(found.size());
        frame.bottomDepths.resize(found.size());
        for (std::size_t b = 0; b < found.size(); ++b) {
            frame.firstReturns[b] = {found[b].range, found[b].intensity, found[b].quality};
            frame.bottomDepths[b] = found[b].depth;
        }
        return frame;
    };
}

void MbesModel::configure(const SonarSpec& spec, bool restartScan) { fan_.configure(spec, restartScan); }

}  // namespace sonarsim::sonar
