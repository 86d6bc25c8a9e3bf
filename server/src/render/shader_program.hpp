// Loads the G-buffer GLSL program from the shaders/ directory at run time.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <osg/Program>

namespace sonarsim::render {

class RenderError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Reads gbuffer.vert and gbuffer.frag from `shaderDir`, with each of
// `defines` (REFRACTION: shaders/gbuffer.vert) defined; throws RenderError
// naming the file that is missing or empty.
osg::ref_ptr<osg::Program> loadGBufferProgram(const std::filesystem::path& shaderDir,
                                              const std::vector<std::string>& defines = {});

}  // namespace sonarsim::render
