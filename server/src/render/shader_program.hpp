// Loads the G-buffer GLSL program from the shaders/ directory at run time.
#pragma once

#include <osg/Program>

#include <filesystem>
#include <stdexcept>

namespace sonarsim::render {

class RenderError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Reads gbuffer.vert and gbuffer.frag from `shaderDir`; throws RenderError
// naming the file that is missing or empty.
osg::ref_ptr<osg::Program> loadGBufferProgram(const std::filesystem::path& shaderDir);

}  // namespace sonarsim::render
