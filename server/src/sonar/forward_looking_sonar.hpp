// The forward-looking (multibeam imaging) sonar: turns the G-buffers of its
// views into a SonarFrame. It knows nothing of GL, sockets or files.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "acoustics/echo_model.hpp"
#include "acoustics/material.hpp"
#include "parallel/worker_pool.hpp"
#include "render/view_spec.hpp"
#include "sonar/beam_lut.hpp"
#include "sonar/fls_config.hpp"
#include "sonar/multipath.hpp"
#include "sonar/range_binner.hpp"
#include "sonar/sea_surface_echo.hpp"
#include "sonar/sonar_frame.hpp"

namespace sonarsim::sonar {

class ForwardLookingSonar {
public:
    // Validates; throws ConfigError. `surfaces` are the scene's (scene::Scene::surfaces),
    // which the G-buffer's surface index points into; without them it holds a Lambert μ.
    // `threads` caps the binning workers (0: one a core).
    explicit ForwardLookingSonar(const FlsConfig& config, const std::vector<acoustics::Material>& surfaces = {},
                                 std::size_t threads = 0);

    const FlsConfig& config() const { return config_; }
    // Takes a config of the same geometry (frequency, gain, output); throws
    // ConfigError if invalid, std::logic_error if the geometry differs.
    void retune(const FlsConfig& config);
    const std::vector<render::ViewSpec>& views() const { return views_; }
    // What the renderer must draw for makeFrame: views(), then, with
    // multipath, all of them again through each image (Multipath::withImages).
    const std::vector<render::ViewSpec>& renderedViews() const { return rendered_; }

    // `gbuffers[i]` is the render of `renderedViews()[i]` at `sonarPose`. Binned in
    // parallel, one share of the beams per core; integer sums make the frame
    // independent of how the work was shared.
    SonarFrame makeFrame(const std::vector<render::GBuffer>& gbuffers, const Pose& sonarPose, std::uint64_t pingNumber,
                         double timestamp, BinningStats* stats = nullptr);

private:
    // The taps of one worker: those of its beams, view by view. Beams are
    // split between workers so that each writes cells of its own, into one
    // accumulator, with about as many taps each.
    struct Share {
        int firstBeam = 0, endBeam = 0;
        std::vector<std::vector<PixelTap>> taps;  // per view
    };
    void splitBeams(std::size_t threads);

    FlsConfig config_;
    std::vector<render::ViewSpec> views_;
    std::vector<render::ViewSpec> rendered_;
    std::vector<Share> shares_;
    std::unique_ptr<parallel::WorkerPool> pool_;
    std::vector<float> beamAzimuths_;
    std::vector<float> binRanges_;
    BinAccumulator bins_;
    acoustics::EchoModel echo_;
    std::vector<acoustics::Material> materials_;
    std::vector<acoustics::SurfaceLaw> laws_;   // for the sound speed in force
    std::optional<Multipath> multipath_;        // multipath.order 1 or 2
    std::optional<SeaSurfaceEcho> seaSurface_;  // surface.wind_speed
    // Speckle, multipath and the surface's echo only: each view pixel's direction in the sonar
    // frame, and speckle's cells' phasors; built on the first ping that needs them.
    std::vector<std::vector<float>> directions_;
    std::optional<SpeckleAccumulator> speckleCells_;
    std::vector<float> speckle_;
    // The Cerqueira simulator's formula only (acoustics::EchoLaw::Cerqueira2016).
    std::optional<MeanAccumulator> means_;
    double cerqueiraAlpha_ = 0.0;  // Np/m, Ainslie–McColm as the Cerqueira simulator computed it
};

}  // namespace sonarsim::sonar
