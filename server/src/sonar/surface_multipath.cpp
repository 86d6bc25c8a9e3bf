#include "sonar/surface_multipath.hpp"

#include <algorithm>

namespace sonarsim::sonar {

SurfaceMultipath::SurfaceMultipath(const acoustics::AcousticConfig& c, double frequency, double soundSpeed)
    : geometry_{0.0, frequency, soundSpeed, c.surfaceRoughness}, surfaceZ_(c.surfaceZ.value_or(0.0)) {}

std::vector<render::ViewSpec> SurfaceMultipath::withImages(const std::vector<render::ViewSpec>& views) {
    std::vector<render::ViewSpec> all = views;
    for (render::ViewSpec v : views) {
        v.mirrored = true;
        all.push_back(v);
    }
    return all;
}

void SurfaceMultipath::prepare(const std::vector<render::GBuffer>& gbuffers,
                               const std::vector<std::vector<float>>& directions, const Pose& pose) {
    const std::size_t views = directions.size();
    geometry_.sonarDepth = std::max(0.0, surfaceZ_ - pose.Pos().Z());
    // The world's up in the sonar frame: a direction's up component is its dot with it.
    const Vec3 up = pose.Rot().Inverse().RotateVector(Vec3(0, 0, 1));
    paths_.resize(views);
    for (std::size_t v = 0; v < views; ++v) {
        paths_[v].resize(3);
        // From the direct view: the cross path; from the mirrored one: ghost and cross.
        const render::GBuffer* sources[3] = {&gbuffers[v], &gbuffers[views + v], &gbuffers[views + v]};
        for (int k = 0; k < 3; ++k) {
            Path& p = paths_[v][k];
            p.gbuffer = *sources[k];
            const std::size_t pixels = static_cast<std::size_t>(p.gbuffer.width) * p.gbuffer.height;
            p.weights.assign(pixels, 0.0f);
            const float* d = directions[v].data();
            for (std::size_t i = 0; i < pixels; ++i) {
                float* px = &p.gbuffer.rgba[4 * i];
                if (px[3] == 0.0f) continue;
                const double u = up.X() * d[3 * i] + up.Y() * d[3 * i + 1] + up.Z() * d[3 * i + 2];
                const acoustics::ImagePath path = k == 0   ? acoustics::crossFromDirect(px[0], u, geometry_)
                                                  : k == 1 ? acoustics::ghostFromImage(px[0], u, geometry_)
                                                           : acoustics::crossFromImage(px[0], u, geometry_);
                px[0] = static_cast<float>(path.range);
                p.weights[i] = static_cast<float>(path.weight);
            }
        }
    }
}

}  // namespace sonarsim::sonar
