#include "render/shader_program.hpp"

#include <fstream>
#include <sstream>

#include <osg/Shader>

namespace sonarsim::render {

namespace {
osg::ref_ptr<osg::Shader> readShader(osg::Shader::Type type, const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) throw RenderError("shader not found: " + file.string());
    std::stringstream text;
    text << in.rdbuf();
    if (text.str().empty()) throw RenderError("shader is empty: " + file.string());
    osg::ref_ptr<osg::Shader> shader = new osg::Shader(type, text.str());
    shader->setFileName(file.string());
    return shader;
}
}  // namespace

osg::ref_ptr<osg::Program> loadGBufferProgram(const std::filesystem::path& dir) {
    osg::ref_ptr<osg::Program> program = new osg::Program;
    program->setName("sonarsim-gbuffer");
    program->addShader(readShader(osg::Shader::VERTEX, dir / "gbuffer.vert"));
    program->addShader(readShader(osg::Shader::FRAGMENT, dir / "gbuffer.frag"));
    // The fragment outputs' names are part of the shader contract.
    program->addBindFragDataLocation("gbuffer", 0);
    program->addBindFragDataLocation("rangeGradient", 1);
    return program;
}

}  // namespace sonarsim::render
