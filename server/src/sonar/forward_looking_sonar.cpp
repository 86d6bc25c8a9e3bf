#include "sonar/forward_looking_sonar.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "acoustics/absorption.hpp"
#include "acoustics/decibels.hpp"
#include "sonar/view_plan.hpp"

namespace sonarsim::sonar {

namespace {
const FlsConfig& validated(const FlsConfig& c) {
    validate(c);
    return c;
}

acoustics::EchoGeometry echoGeometry(const FlsConfig& c) {
    acoustics::EchoGeometry g;
    g.beams = c.beams;
    g.bins = c.bins;
    g.minRange = c.minRange;
    g.binLength = c.binLength();
    g.beamSpacing = c.beamSpacing();
    g.beamWidth = c.beamWidth();
    g.aperture = c.apertureVertical;
    g.frequency = c.frequency;
    g.soundSpeed = c.soundSpeed;
    g.gainDb = c.gainDb;
    g.seed = c.seed;
    return g;
}

// Unit vectors, in the sonar frame (FLU), through each pixel centre of `v`.
std::vector<float> pixelDirections(const render::ViewSpec& v) {
    std::vector<float> d;
    d.reserve(3 * static_cast<size_t>(v.width) * v.height);
    const double cy = std::cos(v.yaw), sy = std::sin(v.yaw);
    for (int row = 0; row < v.height; ++row)
        for (int col = 0; col < v.width; ++col) {
            const PixelRay r = pixelRay(v, col, row);
            // forward (cos yaw, −sin yaw, 0), starboard (−sin yaw, −cos yaw, 0), up (0, 0, 1)
            const double x = cy - r.u * sy, y = -sy - r.u * cy, z = r.w;
            const double n = std::sqrt(x * x + y * y + z * z);
            d.insert(d.end(), {float(x / n), float(y / n), float(z / n)});
        }
    return d;
}
// Each surface's law in water of this sound speed (the impedance ρ_w c).
std::vector<acoustics::SurfaceLaw> surfaceLaws(const std::vector<acoustics::Material>& materials, double soundSpeed) {
    std::vector<acoustics::SurfaceLaw> laws;
    for (const auto& m : materials) laws.emplace_back(m, acoustics::seawaterImpedance(soundSpeed));
    return laws;
}

// The Cerqueira simulator's absorption: Ainslie–McColm in Np/m (docs/cerqueira.md §5), or none.
double cerqueiraAlpha(const FlsConfig& c) {
    if (!c.acoustics.absorption) return 0.0;
    return acoustics::dbPerMetreToNepersPerMetre(acoustics::ainslieMcColmDbPerKm(c.frequency, c.acoustics.water) /
                                                 1000.0);
}
}  // namespace

ForwardLookingSonar::ForwardLookingSonar(const FlsConfig& config, const std::vector<acoustics::Material>& surfaces,
                                         std::size_t threads)
    : config_(validated(config)),
      bins_(config_.beams, {config_.minRange, config_.maxRange, config_.bins}),
      echo_(config_.acoustics, echoGeometry(config_)),
      materials_(surfaces),
      laws_(surfaceLaws(surfaces, config_.soundSpeed)),
      cerqueiraAlpha_(cerqueiraAlpha(config_)) {
    views_ = planViews(config_);
    rendered_ = views_;
    if (config_.acoustics.multipathOrder > 0) {
        multipath_.emplace(config_.acoustics, config_.frequency, config_.soundSpeed);
        rendered_ = multipath_->withImages(views_);
    }
    if (config_.acoustics.surfaceWindSpeed) seaSurface_.emplace(config_.acoustics, config_.frequency);
    for (int b = 0; b < config_.beams; ++b)
        beamAzimuths_.push_back(static_cast<float>(-config_.fovHorizontal / 2.0 + (b + 0.5) * config_.beamSpacing()));
    for (int k = 0; k < config_.bins; ++k)
        binRanges_.push_back(static_cast<float>(config_.minRange + (k + 0.5) * config_.binLength()));
    splitBeams(threads);
}

void ForwardLookingSonar::splitBeams(std::size_t threads) {
    std::vector<std::vector<PixelTap>> luts;
    std::vector<size_t> perBeam(static_cast<size_t>(config_.beams), 0);
    size_t total = 0;
    for (const auto& v : views_) {
        luts.push_back(buildBeamLut(v, config_));
        for (const PixelTap& t : luts.back()) ++perBeam[t.beam];
        total += luts.back().size();
    }
    // A share needs enough taps to be worth a thread's wake-up (tens of µs).
    constexpr size_t kMinTapsPerShare = 20000;
    const size_t cores = threads ? threads : std::max(1u, std::thread::hardware_concurrency());
    const size_t n = std::clamp<size_t>(total / kMinTapsPerShare, 1, std::min<size_t>(cores, config_.beams));
    // Contiguous beams, cut where the running count of taps passes each share's part.
    shares_.assign(n, Share{});
    size_t seen = 0, share = 0;
    for (int b = 0; b < config_.beams; ++b) {
        if (share + 1 < n && seen >= total * (share + 1) / n) {
            shares_[share].endBeam = b;
            shares_[++share].firstBeam = b;
        }
        seen += perBeam[static_cast<size_t>(b)];
    }
    shares_[share].endBeam = config_.beams;
    std::vector<int> owner(static_cast<size_t>(config_.beams));
    for (size_t s = 0; s < n; ++s) {
        std::fill(owner.begin() + shares_[s].firstBeam, owner.begin() + shares_[s].endBeam, int(s));
        shares_[s].taps.resize(views_.size());
    }
    for (size_t i = 0; i < luts.size(); ++i)
        for (const PixelTap& t : luts[i]) shares_[size_t(owner[t.beam])].taps[i].push_back(t);
    pool_ = std::make_unique<parallel::WorkerPool>(n);
}

void ForwardLookingSonar::retune(const FlsConfig& config) {
    if (!sameGeometry(config, config_)) throw std::logic_error("retune: the geometry differs; build a new sonar");
    config_ = validated(config);
    echo_ = acoustics::EchoModel(config_.acoustics, echoGeometry(config_));
    laws_ = surfaceLaws(materials_, config_.soundSpeed);
    cerqueiraAlpha_ = cerqueiraAlpha(config_);
    if (multipath_) multipath_.emplace(config_.acoustics, config_.frequency, config_.soundSpeed);
    if (config_.acoustics.surfaceWindSpeed)
        seaSurface_.emplace(config_.acoustics, config_.frequency);
    else
        seaSurface_.reset();
}

SonarFrame ForwardLookingSonar::makeFrame(const std::vector<render::GBuffer>& gbuffers, const Pose& sonarPose,
                                          std::uint64_t pingNumber, double timestamp, BinningStats* stats) {
    if (gbuffers.size() != rendered_.size())
        throw std::logic_error("makeFrame: one G-buffer per rendered view expected");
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

    const bool seed = config_.acoustics.law == acoustics::EchoLaw::Cerqueira2016;
    const bool speckle = config_.acoustics.speckle && !seed;
    if (seed && !means_) means_.emplace(config_.beams, config_.bins);
    if ((speckle || multipath_ || seaSurface_) && directions_.empty())
        for (const auto& v : views_) directions_.push_back(pixelDirections(v));
    if (speckle && !speckleCells_) speckleCells_.emplace(config_.beams, config_.bins);
    if (multipath_ && !seed) multipath_->prepare(gbuffers, directions_, sonarPose, pool_.get());
    if (seaSurface_ && !seed) seaSurface_->prepare(gbuffers, directions_, sonarPose, pool_.get());
    const RangeWindow window{config_.minRange, config_.maxRange, config_.bins};
    const Surfaces surfaces{materials_.empty() ? nullptr : &laws_};
    const SpeckleField field{nullptr,      sonarPose.Pos(), sonarPose.Rot(), config_.acoustics.speckleCell,
                             echo_.twoK(), config_.seed};

    // Each share clears, fills and finishes only its own beams' cells, so all
    // write one accumulator, and need no merging.
    if (seed) means_->clear();
    f.data.resize(static_cast<size_t>(config_.beams) * config_.bins);
    if (speckle) speckle_.resize(f.data.size());
    std::vector<BinningStats> partial(shares_.size());
    pool_->run([&](size_t w) {
        const Share& share = shares_[w];
        if (!seed) bins_.clearBeams(share.firstBeam, share.endBeam);
        if (speckle) speckleCells_->clearBeams(share.firstBeam, share.endBeam);
        for (size_t i = 0; i < views_.size(); ++i) {
            const std::vector<PixelTap>& taps = share.taps[i];
            if (seed) {
                accumulateCerqueira(gbuffers[i], taps, window, cerqueiraAlpha_, *means_, surfaces);
                continue;
            }
            SpeckleField view = field;
            view.directions = speckle ? &directions_[i] : nullptr;
            const BinningStats s = accumulate(gbuffers[i], taps.data(), taps.data() + taps.size(), bins_, surfaces,
                                              speckle ? &view : nullptr, speckle ? &*speckleCells_ : nullptr);
            partial[w].hits += s.hits;
            partial[w].rejected += s.rejected;
            if (seaSurface_) {
                // Its channel holds μ itself, which bare-μ surfaces give.
                const BinningStats e =
                    accumulate(seaSurface_->gbuffer(i), taps.data(), taps.data() + taps.size(), bins_, Surfaces{},
                               speckle ? &view : nullptr, speckle ? &*speckleCells_ : nullptr);
                partial[w].rejected += e.rejected;
            }
            if (multipath_)
                for (const Multipath::Path& p : multipath_->paths(i))
                    accumulatePath(gbuffers[p.gbuffer], p.ranges.data(), p.weights.data(), taps.data(),
                                   taps.data() + taps.size(), bins_, surfaces);
        }
        if (!seed) bins_.finishBeams(f.data, share.firstBeam, share.endBeam);
        if (speckle) speckleCells_->factorsBeams(speckle_, share.firstBeam, share.endBeam);
    });
    if (seed) {
        // The Cerqueira simulator's gain: ×2g for g in [0, 1], clipped at 1; gain_db 0 is its default g = ½.
        means_->finish(f.data);
        const double gain = acoustics::dbToPowerRatio(config_.gainDb);
        for (float& v : f.data) v = static_cast<float>(std::min(1.0, v * gain));
    } else {
        echo_.apply(f.data, speckle ? &speckle_ : nullptr, pingNumber, pool_.get());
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
