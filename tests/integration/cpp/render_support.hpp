// The renderer for the integration tests: one GL context per process, and
// a frame rendered from SDF text.
#pragma once

#include <memory>

#include "gl/headless_context.hpp"
#include "sonar/fls_pipeline.hpp"
#include "test_support.hpp"

namespace sonarsim::test {

// The real renderer: EGL device when a GPU exists, else Mesa llvmpipe.
inline gl::HeadlessContext& context() {
    static std::unique_ptr<gl::HeadlessContext> ctx = gl::createContext(gl::Backend::Auto);
    return *ctx;
}

struct Rendered {
    sonar::SonarFrame frame;
    std::vector<render::GBuffer> gbuffers;
    std::vector<render::ViewSpec> views;
    std::vector<acoustics::Material> surfaces;  // the scene's
};

// `resourcePaths`: folders outside the world's own that its meshes may come from.
inline Rendered renderWorld(const std::string& sdf, const sonar::FlsConfig& config, const Pose& sonarPose,
                            std::vector<std::filesystem::path> resourcePaths = {}) {
    TempDir dir;
    const auto file = dir.write("world.sdf", sdf);
    scene::Scene scene = scene::loadSdfWorld(file, scene::ResourceResolver(std::move(resourcePaths)));
    sonar::subdivideForRefraction(*scene.root, {&config.acoustics});
    sonar::FlsPipeline pipeline(context(), scene, daemon::defaultShaderDir(), config);
    Rendered r;
    r.frame = pipeline.ping(sonarPose, 0.0);
    r.gbuffers = pipeline.gbuffers();
    r.views = pipeline.sonar().views();
    r.surfaces = scene.surfaces;
    return r;
}

inline double beamEnergy(const sonar::SonarFrame& f, size_t beam) {
    double e = 0;
    for (size_t k = 0; k < f.bins(); ++k) e += f.data[beam * f.bins() + k];
    return e;
}

}  // namespace sonarsim::test
