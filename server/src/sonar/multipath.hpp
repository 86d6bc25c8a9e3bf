// Multipath for one fan of beams, by the image-source method: from the
// G-buffers of its direct views and of the same views drawn through each
// image (the scene mirrored in the sea surface; shifted down twice the
// water's depth, for paths off the seabed then the surface), each path's
// G-buffer, its range in place of the rendered one, and its per-pixel
// weight (MODEL.md, "Multipath"). The binner then bins them like the
// direct echo.
#pragma once

#include <vector>

#include "acoustics/acoustic_config.hpp"
#include "acoustics/image_source.hpp"
#include "geometry/pose.hpp"
#include "parallel/worker_pool.hpp"
#include "render/view_spec.hpp"

namespace sonarsim::sonar {

class Multipath {
public:
    // A path of one view's pixels: which rendered G-buffer, and per pixel its
    // range and its weight (0: none).
    struct Path {
        std::size_t gbuffer = 0;
        std::vector<float> ranges, weights;
    };

    // `config.multipathOrder` ≥ 1; with order 2, `config.seabed` is set.
    Multipath(const acoustics::AcousticConfig& config, double frequency, double soundSpeed);

    // The views a sonar with multipath renders: its own, then all of them
    // through each image in turn.
    std::vector<render::ViewSpec> withImages(const std::vector<render::ViewSpec>& views) const;

    // `directions[v]`: each pixel's unit direction in the sonar frame (3 floats).
    // `gbuffers` are those of withImages(), in its order.
    // With a pool, the views' rows are shared between its workers.
    void prepare(const std::vector<render::GBuffer>& gbuffers, const std::vector<std::vector<float>>& directions,
                 const Pose& sonarPose, parallel::WorkerPool* pool = nullptr);
    // The paths of view `v`, after prepare(): every pair of legs, out and
    // back, but the direct echo's.
    const std::vector<Path>& paths(std::size_t v) const { return paths_[v]; }

private:
    acoustics::Waveguide waveguide_;
    double surfaceZ_;
    std::vector<acoustics::Image> images_;  // Direct first
    std::vector<std::vector<Path>> paths_;
};

}  // namespace sonarsim::sonar
