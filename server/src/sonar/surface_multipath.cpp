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
                               const std::vector<std::vector<float>>& directions, const Pose& pose,
                               parallel::WorkerPool* pool) {
    const std::size_t views = directions.size();
    geometry_.sonarDepth = std::max(0.0, surfaceZ_ - pose.Pos().Z());
    // The world's up in the sonar frame: a direction's up component is its dot with it.
    const Vec3 up = pose.Rot().Inverse().RotateVector(Vec3(0, 0, 1));
    paths_.resize(views);
    for (std::size_t v = 0; v < views; ++v) {
        // From the direct view: the cross path; from the mirrored one: ghost and cross.
        paths_[v].resize(3);
        const std::size_t sources[3] = {v, views + v, views + v};
        const std::size_t pixels = static_cast<std::size_t>(gbuffers[v].width) * gbuffers[v].height;
        for (int k = 0; k < 3; ++k) {
            paths_[v][k].gbuffer = sources[k];
            paths_[v][k].ranges.resize(pixels);
            paths_[v][k].weights.resize(pixels);
        }
        const float* d = directions[v].data();
        const auto share = [&](std::size_t first, std::size_t end) {
            for (int k = 0; k < 3; ++k) {
                const float* px = gbuffers[sources[k]].rgba.data();
                float* ranges = paths_[v][k].ranges.data();
                float* weights = paths_[v][k].weights.data();
                for (std::size_t i = first; i < end; ++i) {
                    if (px[4 * i + 3] == 0.0f) {
                        weights[i] = 0.0f;
                        continue;
                    }
                    const double u = up.X() * d[3 * i] + up.Y() * d[3 * i + 1] + up.Z() * d[3 * i + 2];
                    const double r = px[4 * i];
                    const acoustics::ImagePath path = k == 0   ? acoustics::crossFromDirect(r, u, geometry_)
                                                      : k == 1 ? acoustics::ghostFromImage(r, u, geometry_)
                                                               : acoustics::crossFromImage(r, u, geometry_);
                    ranges[i] = static_cast<float>(path.range);
                    weights[i] = static_cast<float>(path.weight);
                }
            }
        };
        if (pool)
            pool->forRanges(pixels, share);
        else
            share(0, pixels);
    }
}

}  // namespace sonarsim::sonar
