// What the daemon's render thread knows of a sonar: a model that renders
// one ping and hands back the work that finishes it. Each kind (FLS, MSIS,
// SSS) is one model in a folder of its own; makeSonarModel is the one
// place that picks the model for a spec.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>

#include "gl/headless_context.hpp"
#include "scene/sdf_world.hpp"
#include "sonar/fls_pipeline.hpp"
#include "sonar/sonar_frame.hpp"
#include "sonar/sonar_spec.hpp"

namespace sonarsim::sonar {

// What a model renders with; they outlive it.
struct RenderResources {
    gl::HeadlessContext& context;
    const scene::Scene& scene;
    std::filesystem::path shaderDir;
};

class SonarModel {
public:
    // Completes a rendered ping (binning, acoustics) on any thread. It reads
    // buffers that stay as they are until the model's next render() or
    // configure(), so those wait for it to have run.
    using Finish = std::function<SonarFrame(StageTimings&)>;

    virtual ~SonarModel() = default;
    // One ping of the sonar at `sonarPose` (its mount on the vehicle, in the
    // world), stamped `stamp`; on the GL context's thread. The frame's
    // sonarPose is `sonarPose`; its ping number is the caller's to set.
    virtual Finish render(const Pose& sonarPose, double stamp) = 0;
    // A new spec of the same kind: rebuilds what a change of geometry needs
    // and retunes the rest. `restartScan`: a scanning head starts its scan
    // again; otherwise it stays where it is. Throws, and then nothing changed.
    virtual void configure(const SonarSpec& spec, bool restartScan) = 0;
};

// The model of `spec`'s kind, built for its config. Throws what building its pipeline throws.
std::unique_ptr<SonarModel> makeSonarModel(const SonarSpec& spec, const RenderResources& resources);

}  // namespace sonarsim::sonar
