#include "sonar/multipath.hpp"

#include <algorithm>

#include "acoustics/constants.hpp"

namespace sonarsim::sonar {

namespace {
using acoustics::Image;

// How the renderer draws the scene through an image (render::VerticalImage):
// z ↦ 2 z_s − z mirrors it in the surface; z ↦ z − 2 D shifts it down.
render::VerticalImage verticalImage(Image image, double surfaceZ, double waterDepth) {
    switch (image) {
        case Image::Surface:
            return {-1.0, 2.0 * surfaceZ};
        case Image::SeabedSurface:
            return {1.0, -2.0 * waterDepth};
        case Image::Direct:
            break;
    }
    return {};
}
}  // namespace

Multipath::Multipath(const acoustics::AcousticConfig& c, double frequency, double soundSpeed)
    : waveguide_{0.0, frequency, soundSpeed, c.surfaceRoughness, std::nullopt},
      surfaceZ_(c.surfaceZ.value_or(0.0)),
      images_{Image::Direct, Image::Surface} {
    if (c.multipathOrder >= 2 && c.seabed) {
        waveguide_.seabed = acoustics::Seabed{surfaceZ_ - c.seabed->z, c.seabed->density / acoustics::kSeawaterDensity,
                                              c.seabed->soundSpeed / soundSpeed, c.seabed->roughness};
        images_.push_back(Image::SeabedSurface);
    }
}

std::vector<render::ViewSpec> Multipath::withImages(const std::vector<render::ViewSpec>& views) const {
    std::vector<render::ViewSpec> all;
    const double waterDepth = waveguide_.seabed ? waveguide_.seabed->depth : 0.0;
    for (Image image : images_)
        for (render::ViewSpec v : views) {
            v.image = verticalImage(image, surfaceZ_, waterDepth);
            all.push_back(v);
        }
    return all;
}

void Multipath::prepare(const std::vector<render::GBuffer>& gbuffers, const std::vector<std::vector<float>>& directions,
                        const Pose& pose, parallel::WorkerPool* pool) {
    const std::size_t views = directions.size();
    waveguide_.sonarDepth = std::max(0.0, surfaceZ_ - pose.Pos().Z());
    // The world's up in the sonar frame: a direction's up component is its dot with it.
    const Vec3 up = pose.Rot().Inverse().RotateVector(Vec3(0, 0, 1));
    // Every (out, back) pair of legs but (Direct, Direct): the pixel that
    // receives it sees `back`'s image.
    struct Pair {
        Image out, back;
        std::size_t backIndex;
    };
    std::vector<Pair> pairs;
    for (std::size_t b = 0; b < images_.size(); ++b)
        for (Image out : images_)
            if (b != 0 || out != Image::Direct) pairs.push_back({out, images_[b], b});
    paths_.resize(views);
    for (std::size_t v = 0; v < views; ++v) {
        paths_[v].resize(pairs.size());
        const std::size_t pixels = static_cast<std::size_t>(gbuffers[v].width) * gbuffers[v].height;
        for (std::size_t k = 0; k < pairs.size(); ++k) {
            paths_[v][k].gbuffer = pairs[k].backIndex * views + v;
            paths_[v][k].ranges.resize(pixels);
            paths_[v][k].weights.resize(pixels);
        }
        const float* d = directions[v].data();
        const auto share = [&](std::size_t first, std::size_t end) {
            for (std::size_t i = first; i < end; ++i) {
                // One pixel, one direction, for every image's view of it.
                const double u = up.X() * d[3 * i] + up.Y() * d[3 * i + 1] + up.Z() * d[3 * i + 2];
                for (std::size_t k = 0; k < pairs.size(); ++k) {
                    Path& path = paths_[v][k];
                    const float* px = gbuffers[path.gbuffer].rgba.data() + 4 * i;
                    if (px[3] == 0.0f) {
                        path.weights[i] = 0.0f;
                        continue;
                    }
                    const acoustics::ImagePath p =
                        acoustics::imagePath(pairs[k].out, pairs[k].back, px[0], u, waveguide_);
                    path.ranges[i] = static_cast<float>(p.range);
                    path.weights[i] = static_cast<float>(p.weight);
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
