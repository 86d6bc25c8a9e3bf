// Surface multipath for one fan of beams: from the G-buffers of its direct
// views and of the same views drawn mirrored in the sea surface (the image
// sources), each path's G-buffer, its range in place of the rendered one,
// and its per-pixel weight (MODEL.md, "Multipath"). The binner then bins
// them like the direct echo.
#pragma once

#include <vector>

#include "acoustics/acoustic_config.hpp"
#include "acoustics/image_source.hpp"
#include "geometry/pose.hpp"
#include "parallel/worker_pool.hpp"
#include "render/view_spec.hpp"

namespace sonarsim::sonar {

class SurfaceMultipath {
public:
    // A path of one view's pixels: which rendered G-buffer, and per pixel its
    // range and its weight (0: none).
    struct Path {
        std::size_t gbuffer = 0;
        std::vector<float> ranges, weights;
    };

    SurfaceMultipath(const acoustics::AcousticConfig& config, double frequency, double soundSpeed);

    // The views a sonar with multipath renders: its own, then each mirrored.
    static std::vector<render::ViewSpec> withImages(const std::vector<render::ViewSpec>& views);

    // `directions[v]`: each pixel's unit direction in the sonar frame (3 floats).
    // `gbuffers` holds the direct views then the mirrored ones.
    // With a pool, the views' rows are shared between its workers.
    void prepare(const std::vector<render::GBuffer>& gbuffers, const std::vector<std::vector<float>>& directions,
                 const Pose& sonarPose, parallel::WorkerPool* pool = nullptr);
    // The paths of view `v`, after prepare(): the cross path of its direct
    // echoes, then its images' ghost and cross paths.
    const std::vector<Path>& paths(std::size_t v) const { return paths_[v]; }

private:
    acoustics::SurfaceGeometry geometry_;
    double surfaceZ_;
    std::vector<std::vector<Path>> paths_;
};

}  // namespace sonarsim::sonar
