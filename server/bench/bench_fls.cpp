// make bench: times the demo FLS frame stage by stage and writes the results
// (JSON and a markdown table) naming the machine and the GL renderer.
//
// Two scenes: the demo world, and the demo sonar over a 57,800-triangle
// rough seabed mesh, the size of the scene Stonefish was timed on.
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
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

const char* const kStages[] = {"render", "readback", "binning", "end_to_end"};

struct Summary {
    double median, p95, mean;
};

Summary summarise(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    auto rank = [&](double q) { return v[static_cast<size_t>(std::ceil(q * v.size())) - 1]; };
    return {rank(0.5), rank(0.95), std::accumulate(v.begin(), v.end(), 0.0) / v.size()};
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

// A 100 m × 100 m seabed of 170 × 170 cells (57,800 triangles) with
// deterministic bumps up to ±0.5 m, as an OBJ in an SDF world.
fs::path writeRoughSeabedWorld(const fs::path& dir) {
    fs::create_directories(dir);
    constexpr int n = 170;
    constexpr double size = 100.0;
    std::ofstream obj(dir / "seabed.obj");
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double x = size * i / n - size / 2, y = size * j / n - size / 2;
            const double z = 0.3 * std::sin(0.7 * x) * std::cos(0.5 * y) + 0.2 * std::sin(1.9 * x + 1.3 * y);
            obj << "v " << x << ' ' << y << ' ' << z << '\n';
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 1, d = c + 1;
            obj << "f " << a << ' ' << b << ' ' << d << "\nf " << a << ' ' << d << ' ' << c << '\n';
        }
    std::ofstream(dir / "world.sdf")
        << "<?xml version=\"1.0\"?><sdf version=\"1.9\"><world name=\"rough\"><model name=\"seabed\">"
           "<static>true</static><pose>45 0 0 0 0 0</pose><link name=\"l\"><visual name=\"v\"><geometry><mesh>"
           "<uri>seabed.obj</uri></mesh></geometry></visual></link></model></world></sdf>\n";
    return dir / "world.sdf";
}

struct Result {
    std::string name;
    size_t triangles;
    std::string views;
    Summary stages[4];
};

Result timeScene(const std::string& name, const fs::path& scenePath, const daemon::RunConfig& rc,
                 gl::HeadlessContext& context, int frames, int warmup) {
    const scene::Scene world = scene::loadSdfWorld(scenePath, scene::ResourceResolver(rc.resourcePaths));
    daemon::FlsPipeline pipeline(context, world, rc.shaderDir, rc.sonar);
    std::vector<double> samples[4];
    for (int i = -warmup; i < frames; ++i) {
        // The vehicle turns 0.5° per frame so that each frame sees a new view.
        Pose vehicle = rc.vehiclePose;
        vehicle.Rot() = vehicle.Rot() * Quat(0, 0, deg2rad(0.5 * i));
        daemon::StageTimings t;
        pipeline.ping(vehicle * rc.mountPose, 0.1 * i, &t);
        if (i < 0) continue;
        samples[0].push_back(t.renderMs);
        samples[1].push_back(t.readbackMs);
        samples[2].push_back(t.binningMs);
        samples[3].push_back(t.totalMs);
    }
    Result r{name, world.triangles, "", {}};
    for (const auto& v : pipeline.sonar().views())
        r.views += (r.views.empty() ? "" : " + ") + std::to_string(v.width) + "x" + std::to_string(v.height);
    for (int s = 0; s < 4; ++s) r.stages[s] = summarise(samples[s]);
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"sonarsim-bench: times the demo FLS pipeline (render, readback, binning, end to end)"};
    int frames = 200, warmup = 10;
    std::string outDir = "reports/bench", glName = "auto", config = daemon::demoConfigPath().string();
    app.add_option("--frames", frames, "timed frames per scene (>= 100 for the report)")->check(CLI::Range(1, 100000));
    app.add_option("--warmup", warmup, "untimed frames first (shader compilation, caches)")->check(CLI::Range(0, 1000));
    app.add_option("--config", config, "sonar config to time; the demo by default");
    app.add_option("--gl", glName, "GL backend (auto, egl-device, egl-surfaceless)");
    app.add_option("--out", outDir, "folder for fls.json and fls.md");
    CLI11_PARSE(app, argc, argv);

    try {
        daemon::RunConfig rc;
        rc.shaderDir = daemon::defaultShaderDir();
        daemon::loadConfigFile(config, rc);
        daemon::validate(rc);
        auto context = gl::createContext(gl::parseBackend(glName));
        const fs::path roughDir = fs::temp_directory_path() / "sonarsim-bench-rough-seabed";
        const std::vector<Result> results{
            timeScene("demo", rc.scene, rc, *context, frames, warmup),
            timeScene("rough seabed, 57.8k triangles", writeRoughSeabedWorld(roughDir), rc, *context, frames, warmup)};
        fs::remove_all(roughDir);

        const auto& info = context->info();
        const auto& s = rc.sonar;
        char date[32];
        const std::time_t now = std::time(nullptr);
        std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
        nlohmann::json j = {
            {"date", date},
            {"machine", {{"cpu", cpuModel()}, {"cores", std::thread::hardware_concurrency()}}},
            {"gl", {{"backend", info.backend}, {"vendor", info.vendor}, {"renderer", info.renderer}, {"version", info.version}}},
            {"sonar", {{"config", config}, {"fov_deg", rad2deg(s.fovHorizontal)}, {"aperture_deg", rad2deg(s.apertureVertical)},
                       {"beams", s.beams}, {"bins", s.bins}, {"max_range", s.maxRange}}},
            {"frames", frames},
            {"warmup", warmup},
            {"peak_rss_mb", peakRssMb()},
        };
        std::ostringstream md;
        md << "# FLS benchmark\n\n- date: " << date << "\n- machine: " << cpuModel() << ", "
           << std::thread::hardware_concurrency() << " cores\n- GL: " << info.backend << ", " << info.renderer << " ("
           << info.version << ")\n- sonar: " << rad2deg(s.fovHorizontal) << "° × " << rad2deg(s.apertureVertical)
           << "°, " << s.beams << " beams × " << s.bins << " bins, " << s.maxRange << " m\n- frames: " << frames
           << " per scene, after " << warmup << " warm-up\n- peak RSS of the process: " << peakRssMb() << " MB\n";
        for (const auto& r : results) {
            nlohmann::json stages;
            md << "\n## " << r.name << " (" << r.triangles << " triangles; views " << r.views << ")\n\n"
               << "| stage | median ms | p95 ms | mean ms |\n|---|---|---|---|\n";
            for (int k = 0; k < 4; ++k) {
                stages[kStages[k]] = {{"median_ms", r.stages[k].median}, {"p95_ms", r.stages[k].p95}, {"mean_ms", r.stages[k].mean}};
                char row[128];
                std::snprintf(row, sizeof row, "| %s | %.3f | %.3f | %.3f |\n", kStages[k], r.stages[k].median,
                              r.stages[k].p95, r.stages[k].mean);
                md << row;
            }
            j["scenes"].push_back({{"name", r.name}, {"triangles", r.triangles}, {"views", r.views}, {"stages", stages}});
        }
        fs::create_directories(outDir);
        std::ofstream(fs::path(outDir) / "fls.json") << j.dump(2) << "\n";
        std::ofstream(fs::path(outDir) / "fls.md") << md.str();
        std::cout << md.str();
    } catch (const std::exception& e) {
        std::cerr << "sonarsim-bench: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
