#include "render/gbuffer_renderer.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>

#include <osg/Group>
#include <osg/Texture2D>
#include <osg/Uniform>

#include "geometry/osg_pose.hpp"
#include "render/headless_graphics_context.hpp"
#include "render/shader_program.hpp"

namespace sonarsim::render {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

constexpr GLenum kTextureRedType = 0x8C10;  // GL_TEXTURE_RED_TYPE

osg::ref_ptr<osg::Texture2D> floatTarget(int width, int height, GLint internalFormat, GLenum format) {
    osg::ref_ptr<osg::Texture2D> t = new osg::Texture2D;
    t->setTextureSize(width, height);
    t->setInternalFormat(internalFormat);
    t->setSourceFormat(format);
    t->setSourceType(GL_FLOAT);
    // Nearest, no mipmaps: the values are data, never to be blended.
    t->setFilter(osg::Texture::MIN_FILTER, osg::Texture::NEAREST);
    t->setFilter(osg::Texture::MAG_FILTER, osg::Texture::NEAREST);
    t->setResizeNonPowerOfTwoHint(false);
    return t;
}

// Reads a texture back into `dst`. On the first frame, also refuses what OSG
// does silently: an 8-bit target (values clamped to [0, 1]) or no float at all.
void readTexture(osg::State& state, osg::Texture2D& texture, GLint internalFormat, GLenum format, float* dst,
                 bool check) {
    osg::Texture::TextureObject* object = texture.getTextureObject(state.getContextID());
    if (!object) throw RenderError("a G-buffer target was never created (FBO setup failed)");
    glBindTexture(GL_TEXTURE_2D, object->id());
    if (check) {
        GLint actualFormat = 0, redType = 0;
        glGetTexLevelParameteriv(GL_TEXTURE_2D, 0, GL_TEXTURE_INTERNAL_FORMAT, &actualFormat);
        glGetTexLevelParameteriv(GL_TEXTURE_2D, 0, kTextureRedType, &redType);
        if (actualFormat != internalFormat || redType != GL_FLOAT)
            throw RenderError("a G-buffer target is not 32-bit float (internal format " + std::to_string(actualFormat) +
                              ")");
    }
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glGetTexImage(GL_TEXTURE_2D, 0, format, GL_FLOAT, dst);
    glBindTexture(GL_TEXTURE_2D, 0);
}

}  // namespace

osg::Matrixd GBufferRenderer::cameraToWorld(const Pose& sonarPose, double viewYaw) {
    // Rows are the images of the eye axes in the sonar frame (FLU):
    // eye x (right) = -y, eye y (up) = +z, eye z (backwards) = -x.
    const osg::Matrixd eyeToSonar(0, -1, 0, 0,  //
                                  0, 0, 1, 0,   //
                                  -1, 0, 0, 0,  //
                                  0, 0, 0, 1);
    // A positive bearing turns the view to starboard: a negative yaw in FLU.
    return eyeToSonar * osg::Matrixd::rotate(-viewYaw, osg::Vec3d(0, 0, 1)) * toOsgMatrix(sonarPose);
}

GBufferRenderer::GBufferRenderer(gl::HeadlessContext& context, osg::ref_ptr<osg::Node> scene,
                                 osg::ref_ptr<osg::Program> program, std::vector<ViewSpec> views, ClipPlanes clip)
    : views_(std::move(views)), program_(std::move(program)) {
    int maxW = 1, maxH = 1;
    for (const auto& v : views_) {
        maxW = std::max(maxW, v.width);
        maxH = std::max(maxH, v.height);
        GBuffer g;
        g.width = v.width;
        g.height = v.height;
        g.rgba.resize(4 * static_cast<size_t>(v.width) * v.height);
        g.rangeGradient.resize(2 * static_cast<size_t>(v.width) * v.height);
        gbuffers_.push_back(std::move(g));
    }

    gc_ = new HeadlessGraphicsContext(context, maxW, maxH);
    viewer_ = new osgViewer::Viewer;
    // One thread owns the context; OSG must not hop threads or release it.
    viewer_->setThreadingModel(osgViewer::Viewer::SingleThreaded);
    viewer_->setReleaseContextAtEndOfFrameHint(false);
    // OSG would pin the calling thread, and every thread it starts later, to
    // core 0; the daemon's other threads must keep the whole machine.
    viewer_->setUseConfigureAffinity(false);

    osg::ref_ptr<osg::Group> root = new osg::Group;
    root->addChild(scene);
    osg::StateSet* ss = root->getOrCreateStateSet();
    ss->setAttributeAndModes(program_, osg::StateAttribute::ON | osg::StateAttribute::OVERRIDE);
    ss->setMode(GL_CULL_FACE, osg::StateAttribute::OFF | osg::StateAttribute::OVERRIDE);
    ss->setMode(GL_BLEND, osg::StateAttribute::OFF | osg::StateAttribute::OVERRIDE);
    viewer_->setSceneData(root);

    for (size_t i = 0; i < views_.size(); ++i) {
        const ViewSpec& v = views_[i];
        osg::ref_ptr<osg::Camera> cam = new osg::Camera;
        cam->setGraphicsContext(gc_);
        // A custom context has no window to size the viewport from: without
        // this OSG draws nothing and says nothing.
        cam->setViewport(0, 0, v.width, v.height);
        cam->setRenderTargetImplementation(osg::Camera::FRAME_BUFFER_OBJECT);
        Targets t{floatTarget(v.width, v.height, GL_RGBA32F_ARB, GL_RGBA),
                  floatTarget(v.width, v.height, GL_RG32F, GL_RG)};
        cam->attach(osg::Camera::COLOR_BUFFER0, t.gbuffer.get());
        cam->attach(osg::Camera::COLOR_BUFFER1, t.rangeGradient.get());
        targets_.push_back(t);
        cam->attach(osg::Camera::DEPTH_BUFFER, GL_DEPTH_COMPONENT24);
        cam->setClearColor(osg::Vec4(0, 0, 0, 0));  // alpha 0 = no hit
        cam->setClearMask(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        cam->setReferenceFrame(osg::Camera::ABSOLUTE_RF);
        cam->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
        // Small-feature culling would drop a distant post; the master camera's
        // defaults must not override these settings either.
        cam->setCullingMode(osg::CullSettings::VIEW_FRUSTUM_CULLING);
        cam->setInheritanceMask(osg::CullSettings::NO_VARIABLES);
        const double n = clip.nearPlane;
        cam->getOrCreateStateSet()->addUniform(new osg::Uniform(
            "pixelStep", osg::Vec2(float(2 * v.tanHalfWidth / v.width), float(2 * v.tanHalfHeight / v.height))));
        cam->setProjectionMatrixAsFrustum(-n * v.tanHalfWidth, n * v.tanHalfWidth, -n * v.tanHalfHeight,
                                          n * v.tanHalfHeight, n, clip.farPlane);
        viewer_->addSlave(cam, /*useMastersSceneData=*/true);
        cameras_.push_back(cam);
    }
    viewer_->realize();
    if (!viewer_->isRealized()) throw RenderError("OSG could not realise the headless context");
}

GBufferRenderer::~GBufferRenderer() {
    // GL objects must go while the native context still exists (OSMesa
    // crashes otherwise), and the context must be left as a fresh osg::State
    // expects it, since another renderer may follow on it: no client arrays
    // enabled, no buffers bound. Then drop the scene, close the GC (which
    // deletes this context ID's GL objects) and the viewer.
    osg::State& state = *gc_->getState();
    if (osg::Node* scene = viewer_->getSceneData()) scene->releaseGLObjects(&state);
    for (auto& cam : cameras_) cam->releaseGLObjects(&state);
    // A state that never drew has set nothing (nor loaded the GL extensions
    // these calls need).
    if (drawn_) {
        state.disableAllVertexArrays();
        state.unbindVertexBufferObject();
        state.unbindElementBufferObject();
    }
    viewer_->setSceneData(nullptr);
    gc_->close(true);
    viewer_ = nullptr;
    cameras_.clear();
    gc_ = nullptr;
}

void GBufferRenderer::setRefraction(const RefractionTable& table) {
    if (table.columns < 2 || table.rows < 2 || table.texels.size() != 4u * table.columns * table.rows)
        throw RenderError("a refraction table needs 2 × 2 nodes or more, four floats each");
    osg::StateSet* ss = viewer_->getSceneData()->getOrCreateStateSet();
    if (!refractionImage_) {
        refractionImage_ = new osg::Image;
        osg::ref_ptr<osg::Texture2D> texture = new osg::Texture2D;
        texture->setImage(refractionImage_);
        texture->setInternalFormat(GL_RGBA32F_ARB);
        texture->setSourceFormat(GL_RGBA);
        texture->setSourceType(GL_FLOAT);
        // The shader fetches nodes and interpolates itself, in full float.
        texture->setFilter(osg::Texture::MIN_FILTER, osg::Texture::NEAREST);
        texture->setFilter(osg::Texture::MAG_FILTER, osg::Texture::NEAREST);
        texture->setResizeNonPowerOfTwoHint(false);
        constexpr int kUnit = 7;  // clear of any unit a scene's own textures use
        ss->setTextureAttribute(kUnit, texture, osg::StateAttribute::ON | osg::StateAttribute::OVERRIDE);
        ss->addUniform(new osg::Uniform("refractionTable", kUnit));
        ss->addUniform(new osg::Uniform("refractionGrid", osg::Vec3()));
        addUpUniforms();
    }
    // Copied, since the caller's table may go before the upload.
    refractionImage_->setImage(
        table.columns, table.rows, 1, GL_RGBA32F_ARB, GL_RGBA, GL_FLOAT,
        [&] {
            auto* copy = new unsigned char[table.texels.size() * sizeof(float)];
            std::memcpy(copy, table.texels.data(), table.texels.size() * sizeof(float));
            return copy;
        }(),
        osg::Image::USE_NEW_DELETE);
    ss->getUniform("refractionGrid")
        ->set(osg::Vec3(float(table.step), float(table.firstDepth), float(table.sourceDepth)));
}

void GBufferRenderer::addUpUniforms() {
    if (!upInEye_.empty()) return;
    for (auto& cam : cameras_) {
        upInEye_.push_back(new osg::Uniform("upInEye", osg::Vec3(0, 1, 0)));
        cam->getOrCreateStateSet()->addUniform(upInEye_.back());
    }
}

void GBufferRenderer::setSeaSurface(double z) {
    if (!seaSurfaceZ_) {
        addUpUniforms();
        sonarDepth_ = new osg::Uniform("sonarDepth", 0.0f);
        viewer_->getSceneData()->getOrCreateStateSet()->addUniform(sonarDepth_);
    }
    // A point drawn through image (s, o) at depth d' lies truly at depth
    // s d' + z (1 − s) + s o below the surface at z (s = ±1).
    for (size_t i = 0; i < views_.size(); ++i) {
        const VerticalImage& m = views_[i].image;
        const osg::Vec2 depth(float(m.scale), float(z * (1.0 - m.scale) + m.scale * m.offset));
        osg::StateSet* ss = cameras_[i]->getOrCreateStateSet();
        if (osg::Uniform* u = ss->getUniform("imageDepth"))
            u->set(depth);
        else
            ss->addUniform(new osg::Uniform("imageDepth", depth));
    }
    seaSurfaceZ_ = z;
}

const std::vector<GBuffer>& GBufferRenderer::render(const Pose& sonarPose, RenderTimings* timings) {
    if (sonarDepth_) sonarDepth_->set(float(*seaSurfaceZ_ - sonarPose.Pos().Z()));
    for (size_t i = 0; i < views_.size(); ++i) {
        const osg::Matrixd view = osg::Matrixd::inverse(cameraToWorld(sonarPose, views_[i].yaw));
        // Drawn through its image in the view matrix, so that culling sees where the image lies.
        const VerticalImage& m = views_[i].image;
        cameras_[i]->setViewMatrix(
            m.identity() ? view : osg::Matrixd::scale(1, 1, m.scale) * osg::Matrixd::translate(0, 0, m.offset) * view);
        if (!upInEye_.empty()) {
            osg::Vec3d up = osg::Matrixd::transform3x3(osg::Vec3d(0, 0, 1), view);
            up.normalize();
            upInEye_[i]->set(osg::Vec3(up));
        }
    }
    const auto t0 = Clock::now();
    viewer_->frame();
    drawn_ = true;
    glFinish();  // so that readback time excludes rasterisation
    const auto t1 = Clock::now();
    osg::State& state = *gc_->getState();
    const bool check = !firstFrameChecked_;
    if (check) checkProgramLinked();
    for (size_t i = 0; i < views_.size(); ++i) {
        readTexture(state, *targets_[i].gbuffer, GL_RGBA32F_ARB, GL_RGBA, gbuffers_[i].rgba.data(), check);
        readTexture(state, *targets_[i].rangeGradient, GL_RG32F, GL_RG, gbuffers_[i].rangeGradient.data(), check);
    }
    // OSG must re-apply its own texture bindings next frame.
    state.dirtyAllAttributes();
    firstFrameChecked_ = true;
    if (timings) {
        timings->renderMs = std::chrono::duration<double, std::milli>(t1 - t0).count();
        timings->readbackMs = msSince(t1);
    }
    return gbuffers_;
}

void GBufferRenderer::checkProgramLinked() const {
    const osg::Program::PerContextProgram* pcp = program_->getPCP(*gc_->getState());
    if (!pcp || !pcp->isLinked())
        throw RenderError("the G-buffer shader program did not compile or link (see the GLSL log above)");
}

}  // namespace sonarsim::render
