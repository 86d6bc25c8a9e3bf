// Renders the scene's float G-buffer for a set of views at a sonar pose.
//
// One FBO camera per view, with an RGBA32F colour texture (range, cos
// incidence, surface index, hit), an RG32F texture (range gradient) and a
// 24-bit depth buffer, all drawn in one osgViewer frame on the thread that
// owns the context. The textures are read back after the frame, so render
// and readback are timed apart.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <osg/Image>
#include <osg/Node>
#include <osg/Program>
#include <osg/Texture2D>
#include <osg/Uniform>
#include <osgViewer/Viewer>

#include "geometry/pose.hpp"
#include "gl/headless_context.hpp"
#include "render/refraction_table.hpp"
#include "render/view_spec.hpp"

namespace sonarsim::render {

struct RenderTimings {
    double renderMs = 0.0;    // cull + draw + glFinish
    double readbackMs = 0.0;  // glGetTexImage of both targets, all views
};

struct ClipPlanes {
    double nearPlane;
    double farPlane;
};

class GBufferRenderer {
public:
    // `context` must outlive the renderer. Throws RenderError if GL cannot
    // provide what the G-buffer needs (checked on the first frame).
    GBufferRenderer(gl::HeadlessContext& context, osg::ref_ptr<osg::Node> scene, osg::ref_ptr<osg::Program> program,
                    std::vector<ViewSpec> views, ClipPlanes clip);
    ~GBufferRenderer();
    GBufferRenderer(const GBufferRenderer&) = delete;
    GBufferRenderer& operator=(const GBufferRenderer&) = delete;

    // Renders every view at `sonarPose` (sonar frame FLU in world ENU).
    const std::vector<GBuffer>& render(const Pose& sonarPose, RenderTimings* timings = nullptr);

    // From now on, draws every vertex where `table` says a sonar sees it.
    // `program` must be the REFRACTION variant (loadGBufferProgram). A new
    // table replaces the last, for the next render.
    void setRefraction(const RefractionTable& table);
    // The sea surface at world height `z`: nothing above it is drawn, in any
    // view or through any image (ViewSpec::image). `program` must be the
    // IMAGES variant.
    void setSeaSurface(double z);

    // The G-buffers of the last render, one per view (zeros before the first).
    const std::vector<GBuffer>& gbuffers() const { return gbuffers_; }

    // Camera-to-world matrix (OSG row-vector convention) of a view at a pose.
    static osg::Matrixd cameraToWorld(const Pose& sonarPose, double viewYaw);

private:
    struct Targets {
        osg::ref_ptr<osg::Texture2D> gbuffer;
        osg::ref_ptr<osg::Texture2D> rangeGradient;
    };
    void checkProgramLinked() const;
    // The per-view uniform of the world's up in eye coordinates, which the
    // REFRACTION and IMAGES variants use; made on first need.
    void addUpUniforms();

    std::vector<ViewSpec> views_;
    std::vector<GBuffer> gbuffers_;
    std::vector<Targets> targets_;
    osg::ref_ptr<osg::Program> program_;
    osg::ref_ptr<osg::GraphicsContext> gc_;
    osg::ref_ptr<osgViewer::Viewer> viewer_;
    std::vector<osg::ref_ptr<osg::Camera>> cameras_;
    osg::ref_ptr<osg::Image> refractionImage_;         // null: no refraction
    std::vector<osg::ref_ptr<osg::Uniform>> upInEye_;  // per view: the world's up in eye coordinates
    std::optional<double> seaSurfaceZ_;
    osg::ref_ptr<osg::Uniform> sonarDepth_;  // m below the sea surface, each render
    bool firstFrameChecked_ = false;
    bool drawn_ = false;  // a frame has been drawn with this state
};

}  // namespace sonarsim::render
