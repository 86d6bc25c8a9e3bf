#include "sonar/msis/msis_model.hpp"

#include "sonar/msis/msis_kind.hpp"

namespace sonarsim::sonar {

MsisModel::MsisModel(const SonarSpec& spec, const RenderResources& resources)
    : beam_(spec, resources), scan_(msisConfig(spec)) {}

SonarModel::Finish MsisModel::render(const Pose& sonarPose, double stamp) {
    const ScanPing head = scan_.next();
    Finish beam = beam_.render(headPose(sonarPose, head.azimuth), stamp);
    return [beam = std::move(beam), sonarPose, azimuth = float(head.azimuth)](StageTimings& t) {
        SonarFrame frame = beam(t);
        frame.sonarPose = sonarPose;
        for (auto& a : frame.beamAzimuths) a += azimuth;
        return frame;
    };
}

void MsisModel::configure(const SonarSpec& spec, bool restartScan) {
    std::optional<ScanSchedule> restarted;
    if (restartScan) restarted.emplace(msisConfig(spec));  // throws before anything changed
    beam_.configure(spec, restartScan);
    if (restarted) scan_ = *restarted;
}

}  // namespace sonarsim::sonar
