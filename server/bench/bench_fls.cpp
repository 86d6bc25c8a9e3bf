// make bench: times the demo FLS frame stage by stage and writes the results
// (JSON and a markdown table) naming the machine and the GL renderer.
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <thread>

#include "daemon/fls_pipeline.hpp"
#include "daemon/install_paths.hpp"
#include "daemon/run_config.hpp"

namespace fs = std::filesystem;
using namespace sonarsim;

namespace {

struct Summary {
    double median, p95, mean;
};

Summary summarise(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    auto at = [&](double q) { return v[static_cast<size_t>(std::min<double>(v.size() - 1, std::ceil(q * v.size()) - 1))]; };
    return {at(0.5), at(0.95), std::accumulate(v.begin(), v.end(), 0.0) / v.size()};
}

std::string cpuModel() {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);)
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown";
}

double peakRssMb() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss / 1024.0;  // kB on Linux
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"sonarsim-bench: times the demo FLS pipeline (render, readback, binning, end to end)"};
    int frames = 200, warmup = 10;
    std::string outDir = "reports/bench", glName = "auto", config = daemon::demoConfigPath().string();
    app.add_option("--frames", frames, "timed frames (>= 100 for the report)");
    app.add_option("--warmup", warmup, "untimed frames first (shader compilation, caches)");
    app.add_option("--config", config, "sonar config to time; the demo by default");
    app.add_option("--gl", glName, "GL backend (auto, egl-device, egl-surfaceless)");
    app.add_option("--out", outDir, "folder for fls.json and fls.md");
    CLI11_PARSE(app, argc, argv);

    try {
        daemon::RunConfig rc;
        rc.shaderDir = daemon::defaultShaderDir();
        daemon::loadConfigFile(config, rc);
        daemon::validate(rc);
        const scene::Scene world = scene::loadSdfWorld(rc.scene, scene::ResourceResolver(rc.resourcePaths));
        auto context = gl::createContext(gl::parseBackend(glName));
        daemon::FlsPipeline pipeline(*context, world, rc.shaderDir, rc.sonar);

        std::vector<double> render, readback, binning, total;
        for (int i = -warmup; i < frames; ++i) {
            // The vehicle turns 0.5° per frame so that each frame sees a new view.
            Pose vehicle = rc.vehiclePose;
            vehicle.Rot() = vehicle.Rot() * Quat(0, 0, deg2rad(0.5 * i));
            daemon::StageTimings t;
            pipeline.ping(vehicle * rc.mountPose, 0.1 * i, &t);
            if (i < 0) continue;
            render.push_back(t.renderMs);
            readback.push_back(t.readbackMs);
            binning.push_back(t.binningMs);
            total.push_back(t.totalMs);
        }

        const auto& info = context->info();
        nlohmann::json stages;
        for (const auto& [name, v] : {std::pair<const char*, std::vector<double>*>{"render", &render},
                                      {"readback", &readback}, {"binning", &binning}, {"end_to_end", &total}}) {
            const Summary s = summarise(*v);
            stages[name] = {{"median_ms", s.median}, {"p95_ms", s.p95}, {"mean_ms", s.mean}};
        }
        std::string views;
        for (const auto& v : pipeline.sonar().views())
            views += (views.empty() ? "" : " + ") + std::to_string(v.width) + "x" + std::to_string(v.height);
        char date[32];
        const std::time_t now = std::time(nullptr);
        std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
        const auto& s = rc.sonar;
        nlohmann::json j = {
            {"date", date},
            {"machine", {{"cpu", cpuModel()}, {"cores", std::thread::hardware_concurrency()}}},
            {"gl", {{"backend", info.backend}, {"vendor", info.vendor}, {"renderer", info.renderer}, {"version", info.version}}},
            {"config", {{"file", config}, {"fov_deg", rad2deg(s.fovHorizontal)}, {"aperture_deg", rad2deg(s.apertureVertical)},
                        {"beams", s.beams}, {"bins", s.bins}, {"max_range", s.maxRange}, {"views", views},
                        {"triangles", world.triangles}}},
            {"frames", frames},
            {"stages", stages},
            {"peak_rss_mb", peakRssMb()},
        };
        fs::create_directories(outDir);
        std::ofstream(fs::path(outDir) / "fls.json") << j.dump(2) << "\n";

        std::ofstream md(fs::path(outDir) / "fls.md");
        md << "# FLS benchmark\n\n"
           << "- date: " << date << "\n- machine: " << cpuModel() << ", " << std::thread::hardware_concurrency()
           << " cores\n- GL: " << info.backend << ", " << info.renderer << " (" << info.version << ")\n"
           << "- sonar: " << rad2deg(s.fovHorizontal) << "° × " << rad2deg(s.apertureVertical) << "°, " << s.beams
           << " beams × " << s.bins << " bins, " << s.maxRange << " m; views " << views << "; scene "
           << world.triangles << " triangles\n- frames: " << frames << " (after " << warmup << " warm-up)\n\n"
           << "| stage | median ms | p95 ms | mean ms |\n|---|---|---|---|\n";
        for (const char* name : {"render", "readback", "binning", "end_to_end"}) {
            char row[128];
            std::snprintf(row, sizeof row, "| %s | %.3f | %.3f | %.3f |\n", name, stages[name]["median_ms"].get<double>(),
                          stages[name]["p95_ms"].get<double>(), stages[name]["mean_ms"].get<double>());
            md << row;
        }
        md << "\nPeak RSS: " << peakRssMb() << " MB\n";
        std::cout << std::ifstream(fs::path(outDir) / "fls.md").rdbuf();
    } catch (const std::exception& e) {
        std::cerr << "sonarsim-bench: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
