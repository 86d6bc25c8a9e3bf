#include "sonar/forward_looking_sonar.hpp"

#include <algorithm>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "acoustics/decibels.hpp"
#include "sonar/view_plan.hpp"

namespace sonarsim::sonar {

namespace {
const FlsConfig& validated(const FlsConfig& c) {
    validate(c);
    return c;
}
}  // namespace

ForwardLookingSonar::ForwardLookingSonar(const FlsConfig& config)
    : config_(validated(config)) {
    views_ = planViews(config_);
    for (const auto& v : views_) luts_.push_back(buildBeamLut(v, config_));
    for (int b = 0; b < config_.beams; ++b)
        beamAzimuths_.push_back(
            static_cast<float>(-config_.fovHorizontal / 2.0 + (b + 0.5) * config_.beamWidth()));
    for (int k = 0; k < config_.bins; ++k)
        binRanges_.push_back(static_cast<float>(config_.minRange + (k + 0.5) * config_.binLength()));
    // Each worker holds a whole accumulator, cleared and merged every ping:
    // worth it while that is small next to the taps' work. Huge frames (over
    // 4 Mi cells, 32 MB) bin on one thread, which also bounds their memory.
    const size_t cells = static_cast<size_t>(config_.beams) * (config_.bins + 1);
    const size_t threads =
        cells > (size_t{4} << 20) ? 1 : std::clamp<size_t>(std::thread::hardware_concurrency(), 1, views_.size());
    workers_.assign(threads, BinAccumulator(config_.beams, {config_.minRange, config_.maxRange, config_.bins}));
}

void ForwardLookingSonar::retune(const FlsConfig& config) {
    if (!sameGeometry(config, config_)) throw std::logic_error("retune: the geometry differs; build a new sonar");
    config_ = validated(config);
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
    f.frequency = config_.frequency;
    f.beamWidth = config_.beamWidth();
    f.aperture = config_.apertureVertical;
    f.binLength = config_.binLength();
    f.beamAzimuths = beamAzimuths_;
    f.binRanges = binRanges_;
    for (size_t i = 0; i < views_.size(); ++i)
        if (gbuffers[i].width != views_[i].width || gbuffers[i].height != views_[i].height)
            throw std::logic_error("makeFrame: G-buffer size does not match its view");

    // Worker w bins views w, w + n, ...; worker 0 runs on this thread.
    std::vector<BinningStats> partial(workers_.size());
    auto work = [&](size_t w) {
        workers_[w].clear();
        for (size_t i = w; i < views_.size(); i += workers_.size()) {
            const BinningStats s = accumulate(gbuffers[i], luts_[i], workers_[w]);
            partial[w].hits += s.hits;
            partial[w].rejected += s.rejected;
        }
    };
    std::vector<std::thread> threads;
    for (size_t w = 1; w < workers_.size(); ++w) {
        try {
            threads.emplace_back(work, w);
        } catch (const std::system_error&) {
            work(w);  // no thread to be had: do its share here
        }
    }
    work(0);
    for (auto& t : threads) t.join();
    for (size_t w = 1; w < workers_.size(); ++w) workers_[0].merge(workers_[w]);
    workers_[0].finish(f.data);
    if (config_.gainDb != 0.0) {
        const float gain = float(acoustics::dbToPowerRatio(config_.gainDb));
        for (float& v : f.data) v *= gain;
    }
    if (stats) {
        *stats = {};
        for (const auto& s : partial) {
            stats->hits += s.hits;
            stats->rejected += s.rejected;
        }
    }
    return f;
}

}  // namespace sonarsim::sonar
