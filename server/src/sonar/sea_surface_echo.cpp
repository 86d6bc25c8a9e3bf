#include "sonar/sea_surface_echo.hpp"

#include <algorithm>
#include <cmath>

#include "acoustics/decibels.hpp"
#include "acoustics/surface_backscatter.hpp"

namespace sonarsim::sonar {

SeaSurfaceEcho::SeaSurfaceEcho(const acoustics::AcousticConfig& c, double frequency)
    : surfaceZ_(c.surfaceZ.value_or(0.0)), law_(c.surfaceWindSpeed.value_or(0.0), frequency) {}

void SeaSurfaceEcho::prepare(const std::vector<render::GBuffer>& rendered,
                             const std::vector<std::vector<float>>& directions, const Pose& pose,
                             parallel::WorkerPool* pool) {
    const double depth = surfaceZ_ - pose.Pos().Z();
    const Vec3 up = pose.Rot().Inverse().RotateVector(Vec3(0, 0, 1));
    gbuffers_.resize(directions.size());
    for (std::size_t v = 0; v < directions.size(); ++v) {
        const render::GBuffer& scene = rendered[v];
        render::GBuffer& g = gbuffers_[v];
        g.width = scene.width;
        g.height = scene.height;
        const std::size_t pixels = std::size_t(g.width) * g.height;
        g.rgba.assign(4 * pixels, 0.0f);
        g.rangeGradient.assign(2 * pixels, 0.0f);
        const float* d = directions[v].data();
        // The plane's range along pixel i's ray; 0 where the ray never meets it.
        const auto rangeAt = [&](std::size_t i) {
            const double u = up.X() * d[3 * i] + up.Y() * d[3 * i + 1] + up.Z() * d[3 * i + 2];
            return u > 0.0 && depth > 0.0 ? depth / u : 0.0;
        };
        // d range / d pixel along one axis: centred where both neighbours see the plane, else one-sided.
        const auto slope = [&](std::size_t i, bool hasPrev, std::size_t prev, bool hasNext, std::size_t next,
                               double here) {
            const double a = hasPrev ? rangeAt(prev) : 0.0, b = hasNext ? rangeAt(next) : 0.0;
            if (a > 0.0 && b > 0.0) return 0.5 * (b - a);
            if (b > 0.0) return b - here;
            if (a > 0.0) return here - a;
            return 0.0;
        };
        const auto rows = [&](std::size_t first, std::size_t end) {
            for (std::size_t i = first; i < end; ++i) {
                const double r = rangeAt(i);
                if (!(r > 0.0)) continue;
                // Hidden by what the scene puts nearer.
                if (scene.rgba[4 * i + 3] != 0.0f && scene.rgba[4 * i] < r) continue;
                const double cosIncidence = depth / r;  // the sine of the grazing angle
                const double sigma = acoustics::dbToPowerRatio(law_.db(std::asin(std::min(1.0, cosIncidence))));
                const std::size_t col = i % std::size_t(g.width), row = i / std::size_t(g.width);
                const std::size_t w = std::size_t(g.width);
                g.rgba[4 * i] = float(r);
                g.rgba[4 * i + 1] = float(cosIncidence);
                g.rgba[4 * i + 2] = float(sigma / (cosIncidence * cosIncidence));  // μ cos ψ dΩ = σ dΩ / cos ψ
                g.rgba[4 * i + 3] = 1.0f;
                g.rangeGradient[2 * i] = float(slope(i, col > 0, i - 1, col + 1 < w, i + 1, r));
                g.rangeGradient[2 * i + 1] = float(slope(i, row > 0, i - w, row + 1 < std::size_t(g.height), i + w, r));
            }
        };
        if (pool)
            pool->forRanges(pixels, rows);
        else
            rows(0, pixels);
    }
}

}  // namespace sonarsim::sonar
