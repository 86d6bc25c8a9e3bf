// Surface reverberation for one fan of beams: the echo of the sea surface
// itself, a plane at surface.z that the scene does not draw. For each view,
// the G-buffer the plane would give where the rendered scene does not hide
// it, its backscatter law folded into the bare-μ form the binner takes
// (MODEL.md, "Reverberation"). The binner then bins it like the scene.
#pragma once

#include <vector>

#include "acoustics/acoustic_config.hpp"
#include "acoustics/surface_backscatter.hpp"
#include "geometry/pose.hpp"
#include "parallel/worker_pool.hpp"
#include "render/view_spec.hpp"

namespace sonarsim::sonar {

class SeaSurfaceEcho {
public:
    // `config.surfaceZ` and `config.surfaceWindSpeed` are set.
    SeaSurfaceEcho(const acoustics::AcousticConfig& config, double frequency);

    // `rendered[v]` and `directions[v]` (each pixel's unit direction in the
    // sonar frame, 3 floats) of each direct view v < directions.size(); any
    // G-buffers after those (multipath's images) see no surface of their
    // own. With a pool, rows are shared.
    void prepare(const std::vector<render::GBuffer>& rendered, const std::vector<std::vector<float>>& directions,
                 const Pose& sonarPose, parallel::WorkerPool* pool = nullptr);
    // After prepare(): the surface's G-buffer of view `v`. Its surface
    // channel holds the Lambert μ that gives σ_s(θ) dΩ / cos ψ.
    const render::GBuffer& gbuffer(std::size_t v) const { return gbuffers_[v]; }

private:
    double surfaceZ_;
    acoustics::ChapmanHarris law_;
    std::vector<render::GBuffer> gbuffers_;
};

}  // namespace sonarsim::sonar
