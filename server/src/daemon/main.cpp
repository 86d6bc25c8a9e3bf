// sonarsimd: loads the scene, renders the sonar and writes its frame.
#include <unistd.h>

#include <osg/Notify>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <vector>

#include "daemon/cli.hpp"
#include "daemon/fls_pipeline.hpp"
#include "output/fan_image.hpp"
#include "output/npy_writer.hpp"
#include "render/shader_program.hpp"
#include "scene/scene_error.hpp"

namespace fs = std::filesystem;
using namespace sonarsim;

namespace {

// EGL and OSMesa cannot share a process, so the last resort of --gl auto is
// the OSMesa build of this same program, found beside this executable.
[[noreturn]] void execOSMesaBuild(char** argv, const std::string& why) {
    const fs::path self = fs::read_symlink("/proc/self/exe");
    const fs::path osmesa = self.parent_path() / "sonarsimd-osmesa";
    std::cerr << "sonarsimd: no EGL context (" << why << "); running " << osmesa << "\n";
    execv(osmesa.c_str(), argv);
    throw gl::ContextError("no EGL context, and " + osmesa.string() + " could not be run");
}

void writeOutputs(const sonar::SonarFrame& frame, const std::vector<fs::path>& outputs) {
    for (const auto& out : outputs) {
        if (out.has_parent_path()) fs::create_directories(out.parent_path());
        if (out.extension() == ".npy") {
            output::writeNpy(frame, out);
            fs::path meta = out;
            meta += ".json";
            output::writeMetadataJson(frame, meta);
            std::cout << "wrote " << out.string() << " and " << meta.string() << "\n";
        } else {
            output::writeFanImage(frame, out);
            std::cout << "wrote " << out.string() << "\n";
        }
    }
}

int run(int argc, char** argv) {
    int exitCode = -1;
    const daemon::RunConfig config = daemon::parseCommandLine(argc, argv, exitCode);
    if (exitCode >= 0) return exitCode;
    if (!config.once) {
        std::cerr << "sonarsimd: nothing to do: streaming is not available yet; "
                     "use --once --out FILE.npy|FILE.png\n";
        return 2;
    }

    // Fail on bad scenes before paying for a GL context.
    const scene::ResourceResolver resolver = [&] {
        auto paths = config.resourcePaths;
        const auto env = scene::ResourceResolver::environmentPaths();
        paths.insert(paths.end(), env.begin(), env.end());
        return scene::ResourceResolver(paths);
    }();
    const scene::Scene world = scene::loadSdfWorld(config.scene, resolver);

    std::unique_ptr<gl::HeadlessContext> context;
    try {
        context = gl::createContext(config.backend);
    } catch (const gl::ContextError& e) {
        if (config.backend == gl::Backend::Auto && !gl::isOSMesaBuild()) execOSMesaBuild(argv, e.what());
        throw;
    }
    const auto& info = context->info();
    std::cout << "GL backend: " << info.backend << "\nGL_VENDOR: " << info.vendor
              << "\nGL_RENDERER: " << info.renderer << "\nGL_VERSION: " << info.version << "\n";
    std::cout << "scene: " << config.scene.string() << " (" << world.visuals << " visuals, "
              << world.triangles << " triangles)\n";

    daemon::FlsPipeline pipeline(*context, world, config.shaderDir, config.sonar);
    std::cout << "views:";
    for (const auto& v : pipeline.sonar().views()) std::cout << " " << v.width << "x" << v.height;
    std::cout << "\n";

    daemon::StageTimings t;
    sonar::BinningStats stats;
    const sonar::SonarFrame frame = pipeline.ping(config.sonarPose(), 0.0, &t, &stats);
    if (stats.rejected > 0)
        std::cerr << "sonarsimd: warning: " << stats.rejected
                  << " pixel parts had non-finite G-buffer values and were left out\n";
    std::printf("frame: %zu beams x %zu bins; render %.2f ms, readback %.2f ms, binning %.2f ms, "
                "total %.2f ms (first frame, includes shader compilation)\n",
                frame.beams(), frame.bins(), t.renderMs, t.readbackMs, t.binningMs, t.totalMs);
    writeOutputs(frame, config.outputs);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    // Keep log lines even if the process dies.
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    // OSG's notices (an OBJ file without materials, ...) are noise here.
    osg::setNotifyLevel(osg::WARN);
    try {
        return run(argc, argv);
    } catch (const sonar::ConfigError& e) {
        std::cerr << "sonarsimd: invalid configuration: " << e.what() << "\n";
        return 2;
    } catch (const scene::SceneError& e) {
        std::cerr << "sonarsimd: cannot load scene: " << e.what() << "\n";
        return 3;
    } catch (const gl::ContextError& e) {
        std::cerr << "sonarsimd: no GL context: " << e.what() << "\n";
        return 4;
    } catch (const render::RenderError& e) {
        std::cerr << "sonarsimd: rendering failed: " << e.what() << "\n";
        return 5;
    } catch (const std::exception& e) {
        std::cerr << "sonarsimd: error: " << e.what() << "\n";
        return 1;
    }
}
