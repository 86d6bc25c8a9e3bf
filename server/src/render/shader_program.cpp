#include "render/shader_program.hpp"

#include <fstream>
#include <sstream>

#include <osg/Shader>

namespace sonarsim::render {

namespace {
osg::ref_ptr<osg::Shader> readShader(osg::Shader::Type type, const std::filesystem::path& file,
                                     const std::vector<std::string>& defines) {
    std::ifstream in(file);
    if (!in) throw RenderError("shader not found: " + file.string());
    std::stringstream text;
    text << in.rdbuf();
    if (text.str().empty()) throw RenderError("shader is empty: " + file.string());
    // A #define must follow #version, which only comments may precede.
    std::string source = text.str();
    const std::size_t version = source.find("#version");
    if (version == std::string::npos) throw RenderError("shader has no #version line: " + file.string());
    const std::size_t firstLine = source.find('\n', version) + 1;
    std::string block;
    for (const auto& d : defines) block += "#define " + d + "\n";
    source.insert(firstLine, block);
    osg::ref_ptr<osg::Shader> shader = new osg::Shader(type, source);
    shader->setFileName(file.string());
    return shader;
}
}  // namespace

osg::ref_ptr<osg::Program> loadGBufferProgram(const std::filesystem::path& dir,
                                              const std::vector<std::string>& defines) {
    osg::ref_ptr<osg::Program> program = new osg::Program;
    program->setName("sonarsim-gbuffer");
    program->addShader(readShader(osg::Shader::VERTEX, dir / "gbuffer.vert", defines));
    program->addShader(readShader(osg::Shader::FRAGMENT, dir / "gbuffer.frag", defines));
    // The fragment outputs' names are part of the shader contract.
    program->addBindFragDataLocation("gbuffer", 0);
    program->addBindFragDataLocation("rangeGradient", 1);
    return program;
}

}  // namespace sonarsim::render
