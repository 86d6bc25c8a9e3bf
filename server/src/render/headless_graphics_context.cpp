#include "render/headless_graphics_context.hpp"

#include <osg/State>

namespace sonarsim::render {

HeadlessGraphicsContext::HeadlessGraphicsContext(gl::HeadlessContext& native, int width, int height) : native_(native) {
    auto traits = new osg::GraphicsContext::Traits;
    traits->width = width;
    traits->height = height;
    traits->pbuffer = true;
    traits->doubleBuffer = false;
    _traits = traits;
    // A custom context must bring its own State and a fresh context ID, or
    // OSG shares GL object caches with a context that does not exist.
    setState(new osg::State);
    getState()->setGraphicsContext(this);
    getState()->setContextID(osg::GraphicsContext::createNewContextID());
}

}  // namespace sonarsim::render
