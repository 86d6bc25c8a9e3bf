#include "sonar/forward_looking_sonar.hpp"

#include <stdexcept>

#include "sonar/view_plan.hpp"

namespace sonarsim::sonar {

ForwardLookingSonar::ForwardLookingSonar(const FlsConfig& config) : config_(config) {
    validate(config_);
    views_ = planViews(config_);
    for (const auto& v : views_) luts_.push_back(buildBeamLut(v, config_));
    for (int b = 0; b < config_.beams; ++b)
        beamAzimuths_.push_back(
            static_cast<float>(-config_.fovHorizontal / 2.0 + (b + 0.5) * config_.beamWidth()));
    for (int k = 0; k < config_.bins; ++k)
        binRanges_.push_back(static_cast<float>(config_.minRange + (k + 0.5) * config_.binLength()));
}

SonarFrame ForwardLookingSonar::makeFrame(const std::vector<render::GBuffer>& gbuffers,
                                          const Pose& sonarPose, std::uint64_t pingNumber,
                                          double timestamp, BinningStats* stats) const {
    if (gbuffers.size() != views_.size())
        throw std::logic_error("makeFrame: one G-buffer per view expected");
    SonarFrame f;
    f.pingNumber = pingNumber;
    f.timestamp = timestamp;
    f.sonarPose = sonarPose;
    f.soundSpeed = config_.soundSpeed;
    f.beamWidth = config_.beamWidth();
    f.aperture = config_.apertureVertical;
    f.binLength = config_.binLength();
    f.beamAzimuths = beamAzimuths_;
    f.binRanges = binRanges_;
    f.data.assign(static_cast<size_t>(config_.beams) * config_.bins, 0.0f);
    const RangeWindow window{config_.minRange, config_.maxRange, config_.bins};
    BinningStats total;
    for (size_t i = 0; i < views_.size(); ++i) {
        const auto& g = gbuffers[i];
        if (g.width != views_[i].width || g.height != views_[i].height)
            throw std::logic_error("makeFrame: G-buffer size does not match its view");
        const BinningStats s = accumulate(g, luts_[i], window, f.data);
        total.hits += s.hits;
        total.rejected += s.rejected;
    }
    if (stats) *stats = total;
    return f;
}

}  // namespace sonarsim::sonar
