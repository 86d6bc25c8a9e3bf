// Adapts a gl::HeadlessContext to OSG: OSG draws on a context it did not make.
#pragma once

#include <osg/GraphicsContext>

#include "gl/headless_context.hpp"

namespace sonarsim::render {

class HeadlessGraphicsContext : public osg::GraphicsContext {
public:
    HeadlessGraphicsContext(gl::HeadlessContext& native, int width, int height);

    bool valid() const override { return true; }
    bool realizeImplementation() override { return realized_ = native_.makeCurrent(); }
    bool isRealizedImplementation() const override { return realized_; }
    void closeImplementation() override { realized_ = false; }
    bool makeCurrentImplementation() override { return native_.makeCurrent(); }
    bool makeContextCurrentImplementation(osg::GraphicsContext*) override { return native_.makeCurrent(); }
    // The render thread keeps the context current between frames.
    bool releaseContextImplementation() override { return true; }
    void bindPBufferToTextureImplementation(GLenum) override {}
    void swapBuffersImplementation() override {}

    const char* libraryName() const override { return "sonarsim"; }
    const char* className() const override { return "HeadlessGraphicsContext"; }

private:
    gl::HeadlessContext& native_;
    bool realized_ = false;
};

}  // namespace sonarsim::render
