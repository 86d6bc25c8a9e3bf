#include "sonar/fls_pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "render/shader_program.hpp"

namespace sonarsim::sonar {

render::ClipPlanes clipPlanesFor(const FlsConfig& c, const std::vector<render::ViewSpec>& views) {
    // A point at range r lies at depth r / |corner ray| or more; the near
    // plane sits at half that for min_range, but no closer than 5 cm: 24-bit
    // depth then resolves 3 mm at 50 m and 1.2 cm at 100 m (z² / (near · 2²⁴)).
    // Surfaces nearer than the near plane are not drawn, so they neither
    // echo nor shadow. Depth never exceeds range, but the far plane sits at
    // 2 max_range: at grazing incidence a pixel whose centre lies beyond
    // max_range still spreads energy into the last bins (the binner keeps a
    // pixel's returns within [r/2, 3r/2] of its range r).
    double corner = 1.0;
    for (const auto& v : views)
        corner = std::max(corner, std::sqrt(1.0 + v.tanHalfWidth * v.tanHalfWidth + v.tanHalfHeight * v.tanHalfHeight));
    return {std::max(0.05, 0.5 * c.minRange / corner), 2.0 * c.maxRange};
}

namespace {
// The shader's variants a sonar needs (shaders/gbuffer.vert); none for straight rays and no surface.
std::vector<std::string> shaderVariants(const FlsConfig& c, const std::optional<Refraction>& refraction) {
    std::vector<std::string> defines;
    if (refraction) defines.push_back("REFRACTION");
    if (c.acoustics.multipathOrder > 0) defines.push_back("IMAGES");
    return defines;
}
}  // namespace

FlsPipeline::FlsPipeline(gl::HeadlessContext& context, const scene::Scene& scene,
                         const std::filesystem::path& shaderDir, const FlsConfig& config)
    : sonar_(config, scene.surfaces),
      refraction_(
          Refraction::forConfig(sonar_.config().acoustics, sonar_.config().soundSpeed, sonar_.config().maxRange)),
      renderer_(context, scene.root,
                render::loadGBufferProgram(shaderDir, shaderVariants(sonar_.config(), refraction_)),
                sonar_.renderedViews(), clipPlanesFor(sonar_.config(), sonar_.views())) {
    if (sonar_.config().acoustics.multipathOrder > 0) renderer_.setSeaSurface(*sonar_.config().acoustics.surfaceZ);
}

using Clock = std::chrono::steady_clock;

FlsPipeline::Rendered FlsPipeline::render(const Pose& sonarPose, double timestamp) {
    render::RenderTimings rt;
    const auto t0 = Clock::now();
    if (refraction_)
        if (const render::RefractionTable* table = refraction_->update(sonarPose.Pos().Z()))
            renderer_.setRefraction(*table);
    renderer_.render(sonarPose, &rt);
    const double wall = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    return {sonarPose, timestamp, rt.renderMs, rt.readbackMs, wall};
}

SonarFrame FlsPipeline::bin(const Rendered& rendered, StageTimings* timings, BinningStats* stats) {
    const auto t0 = Clock::now();
    SonarFrame frame =
        sonar_.makeFrame(renderer_.gbuffers(), rendered.sonarPose, pingNumber_++, rendered.timestamp, stats);
    const double binning = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (timings) {
        timings->renderMs = rendered.renderMs;
        timings->readbackMs = rendered.readbackMs;
        timings->binningMs = binning;
        timings->totalMs = rendered.wallMs + binning;
    }
    return frame;
}

SonarFrame FlsPipeline::ping(const Pose& sonarPose, double timestamp, StageTimings* timings, BinningStats* stats) {
    return bin(render(sonarPose, timestamp), timings, stats);
}

}  // namespace sonarsim::sonar
