// Wires one fan of beams (an FlsConfig) to the renderer: pose in, SonarFrame
// out, with stage timings. Every sonar kind pings through one or more of
// these (sonar/sonar_model.hpp); it needs a GL context, not the daemon.
#pragma once

#include <filesystem>
#include <memory>

#include "gl/headless_context.hpp"
#include "render/gbuffer_renderer.hpp"
#include "scene/sdf_world.hpp"
#include "sonar/forward_looking_sonar.hpp"
#include "sonar/refraction.hpp"

namespace sonarsim::sonar {

struct StageTimings {
    double renderMs = 0.0;
    double readbackMs = 0.0;
    double binningMs = 0.0;
    double totalMs = 0.0;
    StageTimings& operator+=(const StageTimings& t) {
        renderMs += t.renderMs;
        readbackMs += t.readbackMs;
        binningMs += t.binningMs;
        totalMs += t.totalMs;
        return *this;
    }
};

class FlsPipeline {
public:
    FlsPipeline(gl::HeadlessContext& context, const scene::Scene& scene, const std::filesystem::path& shaderDir,
                const FlsConfig& config);

    SonarFrame ping(const Pose& sonarPose, double timestamp, StageTimings* timings = nullptr,
                    BinningStats* stats = nullptr);

    // ping() in two halves, for a caller that bins one sonar's ping while
    // it renders another's. render() must run on the GL context's thread;
    // bin() may run on any, and reads G-buffers that stay as they are
    // until this pipeline's next render().
    struct Rendered {
        Pose sonarPose;
        double timestamp = 0.0;
        double renderMs = 0.0, readbackMs = 0.0, wallMs = 0.0;
    };
    Rendered render(const Pose& sonarPose, double timestamp);
    SonarFrame bin(const Rendered& rendered, StageTimings* timings = nullptr, BinningStats* stats = nullptr);

    const ForwardLookingSonar& sonar() const { return sonar_; }
    // A config of the same geometry, in place (see sameGeometry).
    void retune(const FlsConfig& config) { sonar_.retune(config); }
    // The last G-buffers, one per view, for inspection and tests.
    const std::vector<render::GBuffer>& gbuffers() const { return renderer_.gbuffers(); }

    // Whether the renderer warps the scene through a layered water column.
    bool refracts() const { return refraction_.has_value(); }

private:
    ForwardLookingSonar sonar_;
    std::optional<Refraction> refraction_;  // none: straight rays, and the plain shader
    render::GBufferRenderer renderer_;
    std::uint64_t pingNumber_ = 0;
};

// Near and far planes that keep every range in [min, max] inside the frusta.
render::ClipPlanes clipPlanesFor(const FlsConfig& config, const std::vector<render::ViewSpec>& views);

}  // namespace sonarsim::sonar
