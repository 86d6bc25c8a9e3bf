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
#include "render/view_spec.hpp"

namespace sonarsim::sonar {

class SurfaceMultipath {
public:
    struct Path {
        render::GBuffer gbuffer;
        std::vector<float> weights;  // per pixel
    };

    SurfaceMultipath(const acoustics::AcousticConfig& config, double frequency, double soundSpeed);

    // The views a sonar with multipath renders: its own, then each mirrored.
    static std::vector<render::ViewSpec> withImages(const std::vector<render::ViewSpec>& views);

    // `directions[v]`: each pixel's unit direction in the sonar frame (3 floats).
    // `gbuffers` holds the direct views then the mirrored ones.
    void prepare(const std::vector<render::GBuffer>& gbuffers, const std::vector<std::vector<float>>& directions,
                 const Pose& sonarPose);
    // The paths of view `v`, after prepare(): the cross path of its direct
    // echoes, then its images' ghost and cross paths.
    const std::vector<Path>& paths(std::size_t v) const { return paths_[v]; }

private:
    acoustics::SurfaceGeometry geometry_;
    double surfaceZ_;
    std::vector<std::vector<Path>> paths_;
};

}  // namespace sonarsim::sonar
