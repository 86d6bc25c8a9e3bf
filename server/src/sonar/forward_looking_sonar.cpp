#include "sonar/forward_looking_sonar.hpp"

#include <stdexcept>

#include "sonar/view_plan.hpp"

namespace sonarsim::sonar {

namespace {
const FlsConfig& validated(const FlsConfig& c) {
    validate(c);
    return c;
}
}  // namespace

ForwardLookingSonar::ForwardLookingSonar(const FlsConfig& config)
    : config_(validated(config)), bins_(config.beams, {config.minRange, config.maxRange, config.bins}) {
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
                                          double timestamp, BinningStats* stats) {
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
    for (size_t i = 0; i < views_.size(); ++i)
        if (gbuffers[i].width != views_[i].width || gbuffers[i].height != views_[i].height)
            throw std::logic_error("makeFrame: G-buffer size does not match its view");

    bins_.clear();
    BinningStats total;
    for (size_t i = 0; i < views_.size(); ++i) {
        const BinningStats s = accumulate(gbuffers[i], luts_[i], bins_);
        total.hits += s.hits;
        total.rejected += s.rejected;
    }
    bins_.finish(f.data);
    if (stats) *stats = total;
    return f;
}

}  // namespace sonarsim::sonar
