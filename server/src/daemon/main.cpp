// sonarsimd: loads the scene, then serves its sonars over the native
// protocol, or with --once renders one frame into files.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <vector>

#include <asio.hpp>
#include <osg/Notify>
#include <unistd.h>

#include "daemon/cli.hpp"
#include "daemon/render_thread.hpp"
#include "daemon/server.hpp"
#include "io/listeners.hpp"
#include "output/fan_image.hpp"
#include "output/npy_writer.hpp"
#include "output/scene_export.hpp"
#include "render/shader_program.hpp"
#include "scene/scene_error.hpp"
#include "sonar/refraction.hpp"
#include "sonar/sonar_kind.hpp"
#include "sonar/sonar_model.hpp"
#include "sonar/view_plan.hpp"

namespace fs = std::filesystem;
using namespace sonarsim;
using Clock = std::chrono::steady_clock;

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

void printContext(const gl::ContextInfo& info) {
    std::cout << "GL backend: " << info.backend << "\nGL_VENDOR: " << info.vendor << "\nGL_RENDERER: " << info.renderer
              << "\nGL_VERSION: " << info.version << "\n";
}

// --once: one frame of the first sonar, into files.
int renderOnce(const daemon::RunConfig& config, const scene::Scene& world, char** argv) {
    std::unique_ptr<gl::HeadlessContext> context;
    try {
        context = gl::createContext(config.backend);
    } catch (const gl::ContextError& e) {
        if (config.backend == gl::Backend::Auto && !gl::isOSMesaBuild()) execOSMesaBuild(argv, e.what());
        throw;
    }
    printContext(context->info());
    // The first sonar's model, as the daemon pings it: an MSIS at its first head angle, an SSS's two channels.
    const sonar::SonarSpec& spec = config.sonars.front();
    std::cout << "views:";
    for (const auto& v : sonar::planViews(spec.fls)) std::cout << " " << v.width << "x" << v.height;
    std::cout << "\n";
    const auto model = sonar::makeSonarModel(spec, {*context, world, config.shaderDir});
    sonar::StageTimings t;
    const sonar::SonarFrame frame = model->render(config.sonarPose(), 0.0)(t);
    std::printf(
        "frame: %zu beams x %zu bins; render %.2f ms, readback %.2f ms, binning %.2f ms, "
        "total %.2f ms (first frame, includes shader compilation)\n",
        frame.beams(), frame.bins(), t.renderMs, t.readbackMs, t.binningMs, t.totalMs);
    writeOutputs(frame, config.outputs);
    return 0;
}

// The daemon: the render thread, and the network on this thread until
// SIGINT or SIGTERM.
int serve(const daemon::RunConfig& config, const scene::Scene& world, char** argv) {
    asio::io_context io;
    std::unique_ptr<daemon::Server> server;
    const auto sink = [&io, &server](daemon::Delivery d) {
        asio::post(io, [&server, d = std::move(d)]() mutable { server->deliver(std::move(d)); });
    };
    std::unique_ptr<daemon::RenderThread> renderer;
    try {
        renderer = std::make_unique<daemon::RenderThread>(config, world, sink);
    } catch (const gl::ContextError& e) {
        if (config.backend == gl::Backend::Auto && !gl::isOSMesaBuild()) execOSMesaBuild(argv, e.what());
        throw;
    }
    printContext(renderer->contextInfo());
    server = std::make_unique<daemon::Server>(io, config, renderer->contextInfo().renderer);
    server->attach(*renderer);

    std::vector<std::unique_ptr<io::Listener>> listeners;
    for (const auto& url : config.listen) {
        listeners.push_back(io::listen(io, io::parseEndpoint(url), [&server](std::unique_ptr<io::ByteChannel> c) {
            server->accept(std::move(c));
        }));
        std::cout << "listening on " << listeners.back()->address() << "\n";
    }
    std::vector<std::shared_ptr<void>> served;  // what the head kinds serve besides their lines
    for (std::size_t h = 0; h < config.heads.size(); ++h) {
        const daemon::HeadSpec& head = config.heads[h];
        const std::string label = "head '" + head.name + "' (" + head.kind->describe(head) + ")";
        for (const auto& url : head.listen) {
            const io::Endpoint at = io::parseEndpoint(url);
            const bool paced = at.kind == io::Endpoint::Kind::Pty;  // a serial port paces itself
            listeners.push_back(io::listen(
                io, at,
                [&server, h, paced](std::unique_ptr<io::ByteChannel> c) { server->acceptHead(std::move(c), h, paced); },
                io::PtyHangups::Reported));
            std::cout << label << " on " << listeners.back()->address() << "\n";
        }
        daemon::HeadServing serving{io, *server, h, label, listeners, served};
        head.kind->serve(head, serving);
    }
    for (const auto& s : config.sonars) {
        std::cout << "sonar '" << s.name << "': " << s.kind->describe(s) << ", ";
        const auto views = sonar::planViews(s.fls);
        std::cout << s.fls.minRange << "-" << s.fls.maxRange << " m, up to " << s.pingRate() << " pings/s; rendered in "
                  << views.size() << (views.size() == 1 ? " view" : " views") << " of " << views[0].width << "x"
                  << views[0].height << " px\n";
    }
    // SIGINT or SIGTERM: no new clients,
    // each connection gets the frame being written and its replies (a head's:
    // the message being written), then the loop stops; after 3 s at most, so
    // a client that does not read cannot hold the daemon.
    asio::signal_set signals(io, SIGINT, SIGTERM);
    asio::steady_timer poll(io);
    Clock::time_point giveUp;
    std::function<void()> stopOnceClosed = [&] {
        const std::size_t open = server->connections();
        if (open > 0 && Clock::now() >= giveUp)
            std::cerr << "sonarsimd: " << open << " connection(s) still open after 3 s; closing them\n";
        if (open == 0 || Clock::now() >= giveUp) return io.stop();
        poll.expires_after(std::chrono::milliseconds(20));
        poll.async_wait([&](const std::error_code&) { stopOnceClosed(); });
    };
    signals.async_wait([&](const std::error_code&, int) {
        std::cout << "sonarsimd: stopping\n";
        // The server refuses what the listeners still hand it; they live on
        // to the end (an accept already completed may still be queued), and
        // take their pty links with them then.
        server->stop(std::chrono::seconds(2));
        giveUp = Clock::now() + std::chrono::seconds(3);
        stopOnceClosed();
    });
    io.run();
    renderer.reset();  // joins the render thread before the server goes
    return 0;
}

int run(int argc, char** argv) {
    int exitCode = -1;
    const daemon::RunConfig config = daemon::parseCommandLine(argc, argv, exitCode);
    if (exitCode >= 0) return exitCode;

    // Fail on bad scenes before paying for a GL context.
    const scene::ResourceResolver resolver = [&] {
        auto paths = config.resourcePaths;
        const auto env = scene::ResourceResolver::environmentPaths();
        paths.insert(paths.end(), env.begin(), env.end());
        return scene::ResourceResolver(paths);
    }();
    scene::Scene world = scene::loadSdfWorld(config.scene, resolver, config.materials);
    std::cout << "scene: " << config.scene.string() << " (" << world.visuals << " visuals, " << world.triangles
              << " triangles)\n";
    std::vector<const acoustics::AcousticConfig*> acoustics;
    for (const auto& s : config.sonars) acoustics.push_back(&s.fls.acoustics);
    if (const auto split = sonar::subdivideForRefraction(*world.root, acoustics))
        std::cout << "refraction: " << split->trianglesBefore << " triangles split into " << split->trianglesAfter
                  << "\n";
    if (config.exportScene) {
        output::exportTriangles(world, *config.exportScene);
        std::cout << "wrote " << config.exportScene->string()
                  << ".triangles.npy, .normals.npy, .surfaces.npy and .surfaces.json\n";
        return 0;
    }
    return config.once ? renderOnce(config, world, argv) : serve(config, world, argv);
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
    } catch (const io::TransportError& e) {
        std::cerr << "sonarsimd: cannot listen: " << e.what() << "\n";
        return 6;
    } catch (const std::exception& e) {
        std::cerr << "sonarsimd: error: " << e.what() << "\n";
        return 1;
    }
}
