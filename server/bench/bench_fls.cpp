// make bench: times the FLS pipeline stage by stage and writes the results
// (JSON and a markdown table) naming the machine and the GL renderer.
//
// Scenes: the demo world, at the accuracy defaults and with every term of
// the acoustic model on; the demo sonar over a 57,800-triangle rough seabed
// mesh, the size of the scene Stonefish was timed on; the 540,800-triangle
// terrain of `make report`; and an Oculus M750d's low-frequency fan, 512
// beams × 1000 rows to 30 m, with its preset's terms, speckle and a noise
// floor, against the 25 pings a second the real head gives there. Then error
// against run time: the demo sonar over a flat seabed, whose returns are
// known in closed form, rendered at 1/4 to 2× the automatic resolution.
// Last, one Ping360 ping (a single beam, as the daemon renders it for an
// emulated head, then quantised and encoded as device_data) over two full
// sweeps of the MSIS demo scene.
//
// It uses only the pipeline's public calls that have not changed since
// 2d1c41c, so that server/bench/compare.py can build this same file against
// an older commit and time both on one machine.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <numeric>
#include <thread>

#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <nlohmann/json.hpp>
#include <osg/Notify>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include "acoustics/material.hpp"
#include "bench_support.hpp"
#include "daemon/install_paths.hpp"
#include "daemon/run_config.hpp"
#include "heads/ping360/ping360_head.hpp"
#include "linear_gradient.hpp"
#include "sonar/fls_pipeline.hpp"
#include "sonar/forward_looking_sonar.hpp"
#include "sonar/msis/msis_config.hpp"
#include "sonar/msis/scan_schedule.hpp"
#include "sonar/presets.hpp"
#include "sonar/refraction.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace sonarsim;
using bench::cpuModel;
using bench::summarise;
using bench::Summary;

namespace {

const char* const kStages[] = {"render", "readback", "binning", "end_to_end"};

// A path as the report should show it: relative to where `make bench` runs
// when it lies below, so that reports name no machine's folders.
std::string shownPath(const fs::path& p) {
    const fs::path rel = fs::absolute(p).lexically_relative(fs::current_path());
    return !rel.empty() && *rel.begin() != ".." ? rel.string() : p.string();
}

// Peak RSS of `sonarsimd --once` on the demo, run beside this executable;
// -1 when it cannot be run.
double daemonPeakRssMb() {
    const fs::path daemon = fs::read_symlink("/proc/self/exe").parent_path() / "sonarsimd";
    const fs::path out = fs::temp_directory_path() / "sonarsim-bench-daemon.npy";
    const std::string outArg = out.string();
    const char* argv[] = {daemon.c_str(), "--once", "--out", outArg.c_str(), nullptr};
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    pid_t pid = 0;
    const int spawned = posix_spawn(&pid, daemon.c_str(), &actions, nullptr, const_cast<char* const*>(argv), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) return -1;
    int status = 0;
    rusage ru{};
    wait4(pid, &status, 0, &ru);
    fs::remove(out);
    fs::path meta = out;
    meta += ".json";
    fs::remove(meta);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? ru.ru_maxrss / 1024.0 : -1;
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

// The terrain of `make report` (tests/reference/accuracy.py, terrain_obj and
// MESH_CONFIG): a 521 × 521 heightfield 80 m square, 540,800 triangles, 8 m
// below a sonar pitched 30° down; vertices and faces in the same order.
fs::path writeTerrainConfig(const fs::path& dir) {
    fs::create_directories(dir);
    constexpr int n = 521;
    constexpr double size = 80.0;
    std::ofstream obj(dir / "terrain.obj");
    obj << "# sonarsim accuracy terrain\n";
    char line[96];
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double x = -size / 2 + i * size / (n - 1) + size / 2 - 5, y = -size / 2 + j * size / (n - 1);
            const double z = 0.6 * std::sin(0.35 * x) * std::cos(0.27 * y) + 0.25 * std::sin(1.3 * x + 0.7 * y) +
                             0.08 * std::cos(3.1 * x - 2.3 * y);
            std::snprintf(line, sizeof line, "v %.5f %.5f %.5f\n", x, y, z);
            obj << line;
        }
    const auto index = [](int i, int j) { return i * n + j + 1; };
    for (int pass = 0; pass < 2; ++pass)
        for (int i = 0; i + 1 < n; ++i)
            for (int j = 0; j + 1 < n; ++j) {
                const int a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1), d = index(i, j + 1);
                obj << "f " << a << ' ' << (pass == 0 ? b : c) << ' ' << (pass == 0 ? c : d) << '\n';
            }
    std::ofstream(dir / "world.sdf")
        << "<?xml version=\"1.0\"?>\n<sdf version=\"1.9\" xmlns:sonarsim=\"urn:sonarsim:sdf\"><world name=\"mesh\">"
           "<model name=\"terrain\"><static>true</static><link name=\"l\"><visual name=\"v\"><geometry><mesh>"
           "<uri>terrain.obj</uri></mesh></geometry><sonarsim:reflectivity>0.3</sonarsim:reflectivity>"
           "</visual></link></model></world></sdf>\n";
    std::ofstream(dir / "sonar.yaml")
        << "scene: world.sdf\nvehicle_pose: {xyz: [0, 0, 8]}\nsonars:\n"
           "  - {name: s, mount: {xyz: [0, 0, 0], rpy_deg: [0, 30, 0]}, fov_deg: 90, aperture_deg: 20, beams: 128,\n"
           "     bins: 300, min_range: 1, max_range: 40, sound_speed: 1500}\n";
    return dir / "sonar.yaml";
}

// Every term of the acoustic model on, as the terms table's last row.
void everyTermOn(acoustics::AcousticConfig& a) {
    a.absorption = a.beamPattern = a.speckle = true;
    a.pulseLength = 200e-6;
    a.noiseFloorDb = -90.0;
    a.gainNoiseDb = 1.0;
}

// The fan an emulated Oculus M750d renders for a low-frequency fire to 30 m
// with 512 beams (heads/oculus: 5 mm rows, at most 1000), with speckle and a
// noise floor on top of its preset's terms.
sonar::FlsConfig oculusFan() {
    sonar::FlsConfig fan = sonar::presetFls("oculus_m750d_lf");
    fan.beams = 512;
    fan.minRange = 0.0;
    fan.maxRange = 30.0;
    fan.bins = 1000;
    fan.acoustics.speckle = true;
    fan.acoustics.noiseFloorDb = -90.0;
    return fan;
}
constexpr double kOculusPromisedHz = 25.0;  // min(40 Hz, c / 2R) at 30 m

struct Result {
    std::string name;
    size_t triangles;
    std::string views;
    Summary stages[4];
};

// The stage timings of `frames` pings after `warmup`, the vehicle turning
// 0.5° per frame so that each frame sees a new view.
std::vector<sonar::StageTimings> timePings(sonar::FlsPipeline& pipeline, const daemon::RunConfig& rc, int frames,
                                           int warmup) {
    std::vector<sonar::StageTimings> out;
    for (int i = -warmup; i < frames; ++i) {
        Pose vehicle = rc.vehiclePose;
        vehicle.Rot() = vehicle.Rot() * Quat(0, 0, deg2rad(0.5 * i));
        sonar::StageTimings t;
        pipeline.ping(vehicle * rc.sonars[0].mount, 0.1 * i, &t);
        if (i >= 0) out.push_back(t);
    }
    return out;
}

Result timeScene(const std::string& name, const fs::path& scenePath, const daemon::RunConfig& rc,
                 gl::HeadlessContext& context, int frames, int warmup,
                 const std::function<void(sonar::FlsConfig&)>& change = {}) {
    const scene::Scene world = scene::loadSdfWorld(scenePath, scene::ResourceResolver(rc.resourcePaths));
    sonar::FlsConfig config = rc.sonars[0].fls;
    if (change) change(config);
    sonar::FlsPipeline pipeline(context, world, rc.shaderDir, config);
    std::vector<double> samples[4];
    for (const auto& t : timePings(pipeline, rc, frames, warmup)) {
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

// Closed-form scenes: a flat seabed at z = 0, and lone walls 20 m ahead of
// (0, 0, 5) whose starboard edges stand at bearings from 15° to 15° + 7/8
// of a beam: the azimuthal detail that the seabed cannot show.
fs::path writeWorld(const fs::path& dir, const std::string& name, const std::string& models) {
    fs::create_directories(dir);
    std::ofstream(dir / name) << "<?xml version=\"1.0\"?><sdf version=\"1.9\"><world name=\"w\">" << models
                              << "</world></sdf>\n";
    return dir / name;
}

std::string staticModel(const std::string& name, const std::string& pose, const std::string& geometry) {
    return "<model name=\"" + name + "\"><static>true</static><pose>" + pose + "</pose><link name=\"l\">" +
           "<visual name=\"v\"><geometry>" + geometry + "</geometry></visual></link></model>";
}

struct Accuracy {
    double scale;  // of the automatic pixel density, per axis
    std::string views;
    double firstReturnErrorM;   // mean |first return − geometry| over all beams
    double energyError;         // mean |E − E_exact| / E_exact over beams wholly inside max range
    double wallEdgeErrorBeams;  // Σ |E − E_exact| over the beams at a wall's edge, in beams' worth
    double medianMs;
};

// A sonar `h` above a flat bed, pitched down by τ: a ray at bearing φ and
// true elevation θ meets the bed at h / (cos θ cos φ sin τ − sin θ cos τ),
// and a beam [φ0, φ1] with aperture ±θh that lies wholly within range
// returns μ sin τ (θh + sin 2θh / 2)(sin φ1 − sin φ0) (unit reflectivity).
std::vector<Accuracy> accuracySweep(const daemon::RunConfig& rc, gl::HeadlessContext& context, int frames) {
    const fs::path dir = fs::temp_directory_path() / "sonarsim-bench-closed-form";
    const scene::Scene bed = scene::loadSdfWorld(
        writeWorld(dir, "bed.sdf",
                   staticModel("bed", "0 0 0 0 0 0", "<plane><normal>0 0 1</normal><size>2000 2000</size></plane>")),
        scene::ResourceResolver());
    std::vector<std::pair<double, scene::Scene>> walls;
    for (int k = 0; k < 8; ++k) {
        const double edge = deg2rad(15) + k * rc.sonars[0].fls.beamSpacing() / 8;
        const double yEdge = -20 * std::tan(edge), width = 300 - yEdge;
        char pose[64], size[64];
        std::snprintf(pose, sizeof pose, "20.5 %.9f 5 0 0 0", yEdge + width / 2);
        std::snprintf(size, sizeof size, "<box><size>1 %.9f 40</size></box>", width);
        walls.emplace_back(edge, scene::loadSdfWorld(writeWorld(dir, "wall" + std::to_string(k) + ".sdf",
                                                                staticModel("wall", pose, size)),
                                                     scene::ResourceResolver()));
    }
    fs::remove_all(dir);
    const double h = 5.0, tau = deg2rad(20.0);
    const Pose pose(0, 0, h, 0, tau, 0);
    const Pose level(0, 0, h, 0, 0, 0);  // looks at the wall, which fills its aperture
    const auto base = sonar::ForwardLookingSonar(rc.sonars[0].fls).views().front();
    std::vector<Accuracy> out;
    for (double scale : {0.25, 0.5, 1.0, 2.0}) {
        sonar::FlsConfig c = rc.sonars[0].fls;
        c.renderSize = sonar::RenderSize{std::max(1, int(std::lround(base.width * scale))),
                                         std::max(1, int(std::lround(base.height * scale)))};
        sonar::FlsPipeline pipeline(context, bed, rc.shaderDir, c);
        // The wall face is 20 m ahead and fills the aperture: a beam [φ0, φ1]
        // on it returns (sin φ1 − sin φ0)(θh + sin 2θh / 2), as cos ψ = cos θ cos φ.
        const double half = c.apertureVertical / 2;
        auto wallEnergy = [&](double phi0, double phi1) {
            return phi1 <= phi0 ? 0.0 : (std::sin(phi1) - std::sin(phi0)) * (half + std::sin(2 * half) / 2);
        };
        double edgeError = 0;
        for (const auto& [edge, wallWorld] : walls) {
            sonar::FlsPipeline wallPipeline(context, wallWorld, rc.shaderDir, c);
            const sonar::SonarFrame wall = wallPipeline.ping(level, 0.0);
            for (size_t b = 0; b < wall.beams(); ++b) {
                const double lo = -c.fovHorizontal / 2 + b * c.beamSpacing(), hi = lo + c.beamSpacing();
                if (hi < edge - 2 * c.beamSpacing() || lo > edge + 2 * c.beamSpacing()) continue;
                double e = 0;
                for (size_t k = 0; k < wall.bins(); ++k) e += wall.data[b * wall.bins() + k];
                edgeError += std::abs(e - wallEnergy(lo, std::min(hi, edge)));
            }
        }
        edgeError /= walls.size() * wallEnergy(deg2rad(15) - c.beamSpacing(), deg2rad(15));
        std::vector<double> ms;
        sonar::SonarFrame f;
        for (int i = -3; i < frames; ++i) {
            sonar::StageTimings t;
            f = pipeline.ping(pose, 0.0, &t);
            if (i >= 0) ms.push_back(t.totalMs);
        }
        auto down = [&](double phi, double theta) {
            return std::cos(theta) * std::cos(phi) * std::sin(tau) - std::sin(theta) * std::cos(tau);
        };
        double rangeError = 0, energyError = 0;
        int rangeBeams = 0, energyBeams = 0;
        for (size_t b = 0; b < f.beams(); ++b) {
            const double lo = -c.fovHorizontal / 2 + b * c.beamSpacing(), hi = lo + c.beamSpacing();
            const double nearPhi = (lo <= 0 && hi >= 0) ? 0.0 : std::min(std::abs(lo), std::abs(hi));
            const double farPhi = std::max(std::abs(lo), std::abs(hi));
            const double first = h / down(nearPhi, -half);
            int k = 0;
            while (k < int(f.bins()) && f.data[b * f.bins() + k] == 0.0f) ++k;
            if (first < c.maxRange && k < int(f.bins())) {
                // The centre of the first bin with energy, against the geometry.
                rangeError += std::abs(c.minRange + k * c.binLength() + c.binLength() / 2 - first);
                ++rangeBeams;
            }
            const double d = down(farPhi, half);
            if (d > 0 && h / d < c.maxRange) {
                double e = 0;
                for (size_t kk = 0; kk < f.bins(); ++kk) e += f.data[b * f.bins() + kk];
                const double exact = std::sin(tau) * (half + std::sin(2 * half) / 2) * (std::sin(hi) - std::sin(lo));
                energyError += std::abs(e - exact) / exact;
                ++energyBeams;
            }
        }
        std::string views;
        for (const auto& v : pipeline.sonar().views())
            views += (views.empty() ? "" : " + ") + std::to_string(v.width) + "x" + std::to_string(v.height);
        out.push_back({scale, views, rangeError / std::max(1, rangeBeams), energyError / std::max(1, energyBeams),
                       edgeError, summarise(ms).median});
    }
    return out;
}

// One Ping360 ping, as the daemon makes it for an emulated head: the head
// takes a transducer message (transmit = 1) for the angle, the daemon
// renders the one-beam FlsConfig of its order at headPose(sonar, azimuth),
// and the head turns the frame into device_data (u8 quantisation and the
// Ping frame). The head turns 1 gradian per ping through full sweeps.
const char* const kPing360Stages[] = {"render", "readback", "binning", "encoding", "end_to_end"};
constexpr int kGradians = 400;
constexpr int kPing360Warmup = 20, kPing360Sweeps = 2;
constexpr double kPing360TargetMs = 1.0;  // end to end, median, 2 CPU cores, llvmpipe
constexpr double kPaperMsisBeamMs = 8.5;  // Cerqueira et al., per MSIS beam, on a GPU

struct Ping360Result {
    double range;      // m, the beam's max range
    int samplePeriod;  // 25 ns ticks in the transducer message
    std::string views;
    double echoFraction;  // of timed pings whose device_data has a non-zero sample
    Summary stages[5];
};

Ping360Result timePing360(const scene::Scene& world, const daemon::RunConfig& rc, gl::HeadlessContext& context,
                          double range) {
    namespace p360 = heads::ping360;
    sonar::FlsConfig beam = sonar::beamConfig(sonar::ping360Config());
    beam.bins = 1200;
    beam.minRange = 0.0;
    beam.maxRange = range;
    // A dB window as a config's default is (-100 to -20 dB); the timing does not depend on it.
    p360::Ping360Head device(beam, -100.0, -20.0);
    // The sample period that gives `range` over 1200 samples: R = sp · 25 ns · n · c / 2.
    const int samplePeriod = int(std::lround(2.0 * range / (25e-9 * beam.bins * beam.soundSpeed)));
    sonar::FlsPipeline pipeline(context, world, rc.shaderDir, beam);
    // The demo_msis vehicle, level at (0, 0, 2.7), with the head 0.3 m above.
    const Pose sonarPose = Pose(0, 0, 2.7, 0, 0, 0) * Pose(0, 0, 0.3, 0, 0, 0);
    std::vector<double> samples[5];
    int echoes = 0;
    using Clock = std::chrono::steady_clock;
    for (int i = -kPing360Warmup; i < kPing360Sweeps * kGradians; ++i) {
        p360::Transducer t;
        t.mode = 1;
        t.angle = std::uint16_t((i + kGradians) % kGradians);
        t.transmitDuration = 32;
        t.samplePeriod = std::uint16_t(samplePeriod);
        t.transmitFrequency = std::uint16_t(std::lround(beam.frequency / 1e3));
        t.numberOfSamples = std::uint16_t(beam.bins);
        t.transmit = 1;
        const heads::Reaction asked = device.handle(p360::message(t));
        if (!asked.ping) throw std::runtime_error("ping360 bench: the head refused the transducer message");
        sonar::StageTimings st;
        const sonar::SonarFrame frame = pipeline.ping(sonar::headPose(sonarPose, asked.ping->azimuth), 0.0, &st);
        const auto t0 = Clock::now();
        const heads::Reaction done = device.onFrame(frame);
        const double encodeMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        if (done.messages.size() != 1) throw std::runtime_error("ping360 bench: the head sent no device_data");
        if (i < 0) continue;
        p360::Parser parser(p360::kMaxPayload);
        parser.feed(done.messages[0].data(), done.messages[0].size());
        const auto reply = parser.next();
        if (!reply || reply->id != p360::id::DeviceData)
            throw std::runtime_error("ping360 bench: no device_data frame");
        const std::string data = p360::DeviceData::decode(reply->payload).data;
        echoes += std::any_of(data.begin(), data.end(), [](char c) { return c != 0; });
        samples[0].push_back(st.renderMs);
        samples[1].push_back(st.readbackMs);
        samples[2].push_back(st.binningMs);
        samples[3].push_back(encodeMs);
        samples[4].push_back(st.totalMs + encodeMs);
    }
    Ping360Result r{range, samplePeriod, "", double(echoes) / samples[0].size(), {}};
    for (const auto& v : pipeline.sonar().views())
        r.views += (r.views.empty() ? "" : " + ") + std::to_string(v.width) + "x" + std::to_string(v.height);
    for (int s = 0; s < 5; ++s) r.stages[s] = summarise(samples[s]);
    return r;
}

}  // namespace

// The cost of each term of the acoustic model on the demo frame, one at a
// time over "every term off", then all together.
struct TermCost {
    std::string name;
    Summary binning, total;  // the binning stage runs the acoustic model
};

std::vector<TermCost> timeAcousticTerms(const daemon::RunConfig& rc, gl::HeadlessContext& context, int frames,
                                        int warmup) {
    using acoustics::AcousticConfig;
    AcousticConfig off;
    off.absorption = false;
    off.tvg = acoustics::Tvg::Off;
    const std::vector<std::pair<std::string, std::function<void(AcousticConfig&)>>> variants{
        {"defaults (absorption + 20log TVG: they cancel, nothing runs)",
         [](AcousticConfig& a) { a = AcousticConfig{}; }},
        {"every term off (TVG off: one multiply a cell)", [](AcousticConfig&) {}},
        {"+ absorption", [](AcousticConfig& a) { a.absorption = true; }},
        {"+ beam pattern (side lobes to -40 dB)", [](AcousticConfig& a) { a.beamPattern = true; }},
        {"+ pulse 200 us (1.5 bins)", [](AcousticConfig& a) { a.pulseLength = 200e-6; }},
        {"+ speckle", [](AcousticConfig& a) { a.speckle = true; }},
        {"+ noise floor -90 dB", [](AcousticConfig& a) { a.noiseFloorDb = -90.0; }},
        {"+ gain noise 1 dB", [](AcousticConfig& a) { a.gainNoiseDb = 1.0; }},
        {"every term on", everyTermOn},
    };
    const scene::Scene world = scene::loadSdfWorld(rc.scene, scene::ResourceResolver(rc.resourcePaths));
    std::vector<TermCost> out;
    for (const auto& [name, change] : variants) {
        sonar::FlsConfig config = rc.sonars[0].fls;
        config.acoustics = off;
        change(config.acoustics);
        sonar::FlsPipeline pipeline(context, world, rc.shaderDir, config);
        std::vector<double> binning, total;
        for (const auto& t : timePings(pipeline, rc, frames, warmup)) {
            binning.push_back(t.binningMs);
            total.push_back(t.totalMs);
        }
        out.push_back({name, summarise(binning), summarise(total)});
    }
    return out;
}

// The water column's terms on the demo frame, each over the same frame
// without it: refraction through a 10 m thermocline from 1520 to 1490 m/s
// (5 to 15 m deep; the sea surface 15 m above the seabed, the sonar inside
// the thermocline at 9.8 m), surface multipath, volume reverberation.
struct WaterTermCost {
    std::string name;
    std::size_t triangles;
    Summary render, binning, total;
};

acoustics::SoundSpeedProfile thermocline() {
    return acoustics::SoundSpeedProfile::fromPoints({{0, 1520}, {5, 1520}, {15, 1490}, {100, 1490}}, "thermocline");
}

std::vector<WaterTermCost> timeWaterTerms(const daemon::RunConfig& rc, gl::HeadlessContext& context, int frames,
                                          int warmup) {
    using acoustics::AcousticConfig;
    const auto layered = [](double maxEdge) {
        return [maxEdge](AcousticConfig& a) {
            a.profile = thermocline();
            a.surfaceZ = 15.0;
            a.refractionMaxEdge = maxEdge;
        };
    };
    const std::vector<std::pair<std::string, std::function<void(AcousticConfig&)>>> variants{
        {"straight rays, no surface (the demo)", [](AcousticConfig&) {}},
        {"uniform profile, refraction on (no warp: nothing runs)",
         [](AcousticConfig& a) {
             a.profile = acoustics::SoundSpeedProfile::fromPoints({{0, 1500}, {100, 1500}});
             a.surfaceZ = 15.0;
         }},
        {"thermocline, refraction off",
         [&](AcousticConfig& a) {
             layered(2.0)(a);
             a.refraction = false;
         }},
        {"thermocline, refraction on, edges split to 8 m", layered(8.0)},
        {"thermocline, refraction on, edges split to 4 m (default)", layered(4.0)},
        {"thermocline, refraction on, edges split to 2 m", layered(2.0)},
        {"thermocline, refraction on, edges split to 1 m", layered(1.0)},
        {"surface 15 m up, multipath order 0", [](AcousticConfig& a) { a.surfaceZ = 15.0; }},
        {"surface 15 m up, multipath order 1",
         [](AcousticConfig& a) {
             a.surfaceZ = 15.0;
             a.multipathOrder = 1;
         }},
        {"surface 15 m up, sand seabed, multipath order 2",
         [](AcousticConfig& a) {
             a.surfaceZ = 15.0;
             a.multipathOrder = 2;
             const auto& m = acoustics::builtinMaterials();
             const auto sand = std::find_if(m.begin(), m.end(), [](const auto& x) { return x.name == "sand"; });
             a.seabed = AcousticConfig::SeabedPlane{0.0, "sand", *sand->density, *sand->soundSpeed, 0.0};
         }},
        {"surface 15 m up, its own echo (wind 5 m/s)",
         [](AcousticConfig& a) {
             a.surfaceZ = 15.0;
             a.surfaceWindSpeed = 5.0;
         }},
        {"volume reverberation S_v = -70 dB", [](AcousticConfig& a) { a.volumeScatteringDb = -70.0; }},
        {"volume reverberation S_v = -70 dB, speckled",
         [](AcousticConfig& a) {
             a.volumeScatteringDb = -70.0;
             a.speckle = true;
         }},
        {"speckle alone (the row above, less the volume)", [](AcousticConfig& a) { a.speckle = true; }},
    };
    std::vector<WaterTermCost> out;
    for (const auto& [name, change] : variants) {
        scene::Scene world = scene::loadSdfWorld(rc.scene, scene::ResourceResolver(rc.resourcePaths));
        sonar::FlsConfig config = rc.sonars[0].fls;
        change(config.acoustics);
        const auto split = sonar::subdivideForRefraction(*world.root, {&config.acoustics});
        sonar::FlsPipeline pipeline(context, world, rc.shaderDir, config);
        std::vector<double> render, binning, total;
        for (const auto& t : timePings(pipeline, rc, frames, warmup)) {
            render.push_back(t.renderMs + t.readbackMs);
            binning.push_back(t.binningMs);
            total.push_back(t.totalMs);
        }
        out.push_back({name, split ? split->trianglesAfter : world.triangles, summarise(render), summarise(binning),
                       summarise(total)});
    }
    return out;
}

// Refraction's error against run time, from the closed form of a linear
// gradient (tests/support/linear_gradient.hpp): the demo's fan, 5 m deep
// and pitched 30° down, over a seabed 35 m deep in water whose speed falls
// 1 m/s per metre from 1520 m/s at the surface. Each beam's first echo
// against the earliest arrival over its directions; beams whose seabed lies
// beyond max range are left out.
struct RefractionAccuracy {
    std::string setting;
    std::size_t triangles;
    double meanErrorM, maxErrorM, medianMs;
};

std::vector<RefractionAccuracy> refractionSweep(const daemon::RunConfig& rc, gl::HeadlessContext& context, int frames) {
    const test::LinearGradient water{1520.0, -1.0};
    const double zs = 5.0, zb = 35.0, pitch = deg2rad(30.0);
    const fs::path dir = fs::temp_directory_path() / "sonarsim-bench-refraction";
    const fs::path file =
        writeWorld(dir, "bed.sdf",
                   staticModel("bed", "0 0 -35 0 0 0", "<plane><normal>0 0 1</normal><size>400 400</size></plane>"));
    std::vector<RefractionAccuracy> out;
    for (double edge : {0.0, 16.0, 8.0, 4.0, 2.0, 1.0}) {
        scene::Scene world = scene::loadSdfWorld(file, scene::ResourceResolver());
        sonar::FlsConfig c = rc.sonars[0].fls;
        c.acoustics.profile = water.profile(50.0);
        c.acoustics.surfaceZ = 0.0;
        c.acoustics.refraction = edge > 0.0;
        c.acoustics.refractionMaxEdge = edge > 0.0 ? edge : 4.0;
        c.soundSpeed = water.speed(zs);
        const auto split = sonar::subdivideForRefraction(*world.root, {&c.acoustics});
        sonar::FlsPipeline pipeline(context, world, rc.shaderDir, c);
        const Pose pose(0, 0, -zs, 0, pitch, 0);
        std::vector<double> ms;
        sonar::SonarFrame f;
        for (int i = -3; i < frames; ++i) {
            sonar::StageTimings t;
            f = pipeline.ping(pose, 0.1 * i, &t);
            if (i >= 0) ms.push_back(t.totalMs);
        }
        double sum = 0, worst = 0;
        int counted = 0;
        const double half = c.beamSpacing() / 2, halfAp = c.apertureVertical / 2;
        for (std::size_t b = 0; b < f.beams(); ++b) {
            double expected = 1e9;
            for (int i = 0; i <= 10; ++i)
                for (int j = 0; j <= 40; ++j) {
                    const double az = f.beamAzimuths[b] - half + 2 * half * i / 10, el = -halfAp + 2 * halfAp * j / 40;
                    if (const auto t = water.timeToDepth(zs, test::worldGrazing(pitch, az, el), zb))
                        expected = std::min(expected, c.soundSpeed * *t);
                }
            if (expected > c.maxRange - 1.0) continue;
            const float* line = f.data.data() + b * f.bins();
            const int k = test::firstBinAbove(f, b, 1e-3f * *std::max_element(line, line + f.bins()));
            const double error = k >= 0 ? std::abs(f.binRanges[k] - expected) : c.maxRange;
            sum += error;
            worst = std::max(worst, error);
            ++counted;
        }
        out.push_back(
            {edge > 0.0 ? "edges split to " + std::to_string(int(edge)) + " m" : "straight rays (refraction off)",
             split ? split->trianglesAfter : world.triangles, sum / std::max(1, counted), worst, summarise(ms).median});
    }
    fs::remove_all(dir);
    return out;
}

// What rebuilding the refraction table costs, which a sonar pays each ping its depth moves by a centimetre.
Summary timeRefractionTable(double maxRange) {
    std::vector<double> ms;
    for (int i = 0; i < 30; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        const render::RefractionTable t =
            sonar::refractionTable(thermocline(), 9.0 + 0.01 * i, 1505.0, 1.2 * maxRange * 1520 / 1490);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        if (t.texels.empty()) std::abort();
    }
    return summarise(ms);
}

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
    osg::setNotifyLevel(osg::WARN);  // as sonarsimd does

    try {
        // First, while this process is small: a spawned child's peak RSS
        // starts from its parent's until it execs.
        const double daemonRss = daemonPeakRssMb();
        daemon::RunConfig rc;
        rc.shaderDir = daemon::defaultShaderDir();
        daemon::loadConfigFile(config, rc);
        daemon::validate(rc);
        auto context = gl::createContext(gl::parseBackend(glName));
        const fs::path roughDir = fs::temp_directory_path() / "sonarsim-bench-rough-seabed";
        const fs::path terrainDir = fs::temp_directory_path() / "sonarsim-bench-terrain";
        daemon::RunConfig terrain;
        terrain.shaderDir = rc.shaderDir;
        daemon::loadConfigFile(writeTerrainConfig(terrainDir), terrain);
        daemon::validate(terrain);
        daemon::RunConfig oculus = rc;
        oculus.sonars[0].fls = oculusFan();
        const std::vector<Result> results{
            timeScene("demo", rc.scene, rc, *context, frames, warmup),
            timeScene("demo, every acoustic term on", rc.scene, rc, *context, frames, warmup,
                      [](sonar::FlsConfig& c) { everyTermOn(c.acoustics); }),
            timeScene("rough seabed, 57.8k triangles", writeRoughSeabedWorld(roughDir), rc, *context, frames, warmup),
            timeScene("terrain of make report", terrain.scene, terrain, *context, frames / 2, warmup),
            timeScene("Oculus M750d LF fan, 512 beams × 1000 rows to 30 m, preset + speckle + noise floor", rc.scene,
                      oculus, *context, frames / 2, warmup)};
        fs::remove_all(roughDir);
        fs::remove_all(terrainDir);
        const std::vector<Accuracy> sweep = accuracySweep(rc, *context, std::max(20, frames / 4));
        const std::vector<TermCost> terms = timeAcousticTerms(rc, *context, std::max(50, frames / 2), warmup);
        const std::vector<WaterTermCost> water = timeWaterTerms(rc, *context, std::max(50, frames / 2), warmup);
        const Summary table = timeRefractionTable(rc.sonars[0].fls.maxRange);
        const std::vector<RefractionAccuracy> bending = refractionSweep(rc, *context, std::max(20, frames / 5));
        const fs::path msisScene = daemon::defaultSceneDir() / "demo_msis" / "world.sdf";
        const scene::Scene msisWorld = scene::loadSdfWorld(msisScene, scene::ResourceResolver(rc.resourcePaths));
        std::vector<Ping360Result> ping360;
        for (double range : {10.0, 50.0}) ping360.push_back(timePing360(msisWorld, rc, *context, range));

        const auto& info = context->info();
        const auto& s = rc.sonars[0].fls;
        char date[32];
        const std::time_t now = std::time(nullptr);
        std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
        nlohmann::json j = {
            {"date", date},
            {"machine", {{"cpu", cpuModel()}, {"cores", std::thread::hardware_concurrency()}}},
            {"gl",
             {{"backend", info.backend},
              {"vendor", info.vendor},
              {"renderer", info.renderer},
              {"version", info.version}}},
            {"sonar",
             {{"config", shownPath(config)},
              {"fov_deg", rad2deg(s.fovHorizontal)},
              {"aperture_deg", rad2deg(s.apertureVertical)},
              {"beams", s.beams},
              {"bins", s.bins},
              {"max_range", s.maxRange}}},
            {"frames", frames},
            {"warmup", warmup},
            {"peak_rss_mb", peakRssMb()},
            {"daemon_peak_rss_mb", daemonRss},
        };
        std::ostringstream md;
        md << "# FLS benchmark\n\n- date: " << date << "\n- machine: " << cpuModel() << ", "
           << std::thread::hardware_concurrency() << " cores\n- GL: " << info.backend << ", " << info.renderer << " ("
           << info.version << ")\n- sonar: " << rad2deg(s.fovHorizontal) << "° × " << rad2deg(s.apertureVertical)
           << "°, " << s.beams << " beams × " << s.bins << " bins, " << s.maxRange << " m\n- frames: " << frames
           << " per scene, after " << warmup << " warm-up\n- peak RSS: " << daemonRss
           << " MB for `sonarsimd --once` on the demo, " << peakRssMb() << " MB for this benchmark process\n";
        for (const auto& r : results) {
            nlohmann::json stages;
            md << "\n## " << r.name << " (" << r.triangles << " triangles; views " << r.views << ")\n\n"
               << "| stage | median ms | p95 ms | mean ms |\n|---|---|---|---|\n";
            for (int k = 0; k < 4; ++k) {
                stages[kStages[k]] = {
                    {"median_ms", r.stages[k].median}, {"p95_ms", r.stages[k].p95}, {"mean_ms", r.stages[k].mean}};
                char row[128];
                std::snprintf(row, sizeof row, "| %s | %.3f | %.3f | %.3f |\n", kStages[k], r.stages[k].median,
                              r.stages[k].p95, r.stages[k].mean);
                md << row;
            }
            j["scenes"].push_back(
                {{"name", r.name}, {"triangles", r.triangles}, {"views", r.views}, {"stages", stages}});
            if (r.name.rfind("Oculus", 0) == 0)
                md << "\nAt " << std::lround(1000.0 / r.stages[3].median) << " pings a second (median) it "
                   << (1000.0 / r.stages[3].median >= kOculusPromisedHz ? "keeps" : "falls short of") << " the "
                   << kOculusPromisedHz << " the real head gives at 30 m, min(40 Hz, c / 2R).\n";
        }
        md << "\n## Error against run time (flat seabed 5 m below, sonar 20° down)\n\n"
           << "First-return error: mean |centre of the first bin with energy − exact first return| over all "
              "beams (one bin is "
           << s.binLength()
           << " m). Energy error: mean relative error of each beam's total against the "
              "closed form, over beams wholly inside max range. Wall-edge error: a level sonar looks at walls whose "
              "edges stand at 8 bearings across one beam from 15°; the sum of |E − E_exact| over the beams "
              "at the edge, in beams' worth of wall returns, averaged over the 8 (azimuthal detail, which the seabed "
              "cannot show). Timings are for the "
              "seabed frame.\n\n"
           << "| pixel density | views | first-return error m | energy error | wall-edge error, beams | "
              "median end-to-end ms |\n|---|---|---|---|---|---|\n";
        for (const auto& a : sweep) {
            char row[192];
            std::snprintf(row, sizeof row, "| %.2f× | %s | %.4f | %.2e | %.3f | %.3f |\n", a.scale, a.views.c_str(),
                          a.firstReturnErrorM, a.energyError, a.wallEdgeErrorBeams, a.medianMs);
            md << row;
            j["error_vs_time"].push_back({{"pixel_density", a.scale},
                                          {"views", a.views},
                                          {"first_return_error_m", a.firstReturnErrorM},
                                          {"energy_relative_error", a.energyError},
                                          {"wall_edge_error_beams", a.wallEdgeErrorBeams},
                                          {"median_ms", a.medianMs}});
        }
        md << "\n## Acoustic model terms (demo scene; " << std::max(50, frames / 2)
           << " frames each)\n\nEach row is every term off plus one, except the first and last. The binning "
              "stage runs the acoustic model after the binner; the render and readback stages do not change.\n\n"
           << "| terms | binning + model median ms | p95 ms | end-to-end median ms | p95 ms |\n|---|---|---|---|---|\n";
        for (const auto& t : terms) {
            char row[256];
            std::snprintf(row, sizeof row, "| %s | %.3f | %.3f | %.3f | %.3f |\n", t.name.c_str(), t.binning.median,
                          t.binning.p95, t.total.median, t.total.p95);
            md << row;
            j["acoustic_terms"].push_back({{"terms", t.name},
                                           {"binning_ms", {{"median", t.binning.median}, {"p95", t.binning.p95}}},
                                           {"end_to_end_ms", {{"median", t.total.median}, {"p95", t.total.p95}}}});
        }
        md << "\n## Water column terms (demo scene; " << std::max(50, frames / 2)
           << " frames each)\n\nRefraction through a 10 m thermocline from 1520 to 1490 m/s (5–15 m deep, the sea "
              "surface 15 m above the seabed: the sonar at 9.8 m, inside it), multipath off the surface and the "
              "seabed, the surface's echo, and volume "
              "reverberation, each over the demo frame. Render includes readback and, with refraction, the "
              "table's upload. Triangles: after refraction splits them (the demo's seabed is one 400 m square).\n\n"
           << "| terms | triangles | render median ms | binning median ms | end-to-end median ms | p95 ms | × the demo "
              "|\n|---|---|---|---|---|---|---|\n";
        for (const auto& t : water) {
            char row[320];
            std::snprintf(row, sizeof row, "| %s | %zu | %.3f | %.3f | %.3f | %.3f | %.2f |\n", t.name.c_str(),
                          t.triangles, t.render.median, t.binning.median, t.total.median, t.total.p95,
                          t.total.median / water.front().total.median);
            md << row;
            j["water_terms"].push_back({{"terms", t.name},
                                        {"triangles", t.triangles},
                                        {"render_ms", {{"median", t.render.median}}},
                                        {"binning_ms", {{"median", t.binning.median}}},
                                        {"end_to_end_ms", {{"median", t.total.median}, {"p95", t.total.p95}}}});
        }
        md << "\nRebuilding the refraction table (256 × 512 nodes, the thermocline, the demo's range), which a "
              "sonar pays on each ping its depth moves by a centimetre or more: median "
           << table.median << " ms, p95 " << table.p95 << " ms.\n";
        j["refraction_table_ms"] = {{"median", table.median}, {"p95", table.p95}};
        md << "\n## Refraction: error against run time (closed form of a linear gradient)\n\nThe demo's fan 5 m "
              "deep, pitched 30° down, over a seabed 35 m deep; the speed falls 1 m/s per metre from 1520 m/s at "
              "the surface, whose rays are arcs of circles. Error: |centre of each beam's first bin with echo − "
              "the earliest arrival c0·t over the beam's directions|, over the beams whose seabed lies within "
              "range (one bin is "
           << s.binLength()
           << " m).\n\n| setting | triangles | mean error m | worst error m | median ms |\n|---|---|---|---|---|\n";
        for (const auto& a : bending) {
            char row[200];
            std::snprintf(row, sizeof row, "| %s | %zu | %.4f | %.4f | %.3f |\n", a.setting.c_str(), a.triangles,
                          a.meanErrorM, a.maxErrorM, a.medianMs);
            md << row;
            j["refraction_error_vs_time"].push_back({{"setting", a.setting},
                                                     {"triangles", a.triangles},
                                                     {"mean_error_m", a.meanErrorM},
                                                     {"worst_error_m", a.maxErrorM},
                                                     {"median_ms", a.medianMs}});
        }
        md << "\n## Ping360 ping (" << shownPath(msisScene) << ", " << msisWorld.triangles << " triangles)\n\n"
           << "One ping of an emulated Ping360 as the daemon makes it: a single "
           << rad2deg(sonar::ping360Config().beamWidth) << "° × " << rad2deg(sonar::ping360Config().apertureVertical)
           << "° beam of 1200 bins from 0 m, rendered with the head turned by `headPose` 1 gradian per ping from "
              "the sonar at (0, 0, 3), level, then quantised and encoded as `device_data` by `Ping360Head::onFrame` "
              "(the encoding stage). "
           << kPing360Sweeps << " full sweeps of " << kGradians << " pings after " << kPing360Warmup
           << " warm-up. End to end is the pipeline's total plus encoding.\n\n"
           << "Target: end to end ≤ " << kPing360TargetMs
           << " ms median on 2 CPU cores with llvmpipe (Cerqueira et al. took " << kPaperMsisBeamMs
           << " ms per MSIS beam on a GPU).\n\n"
           << "Compute time only: the daemon's realistic timing (motor step, the 2R/c listen, the line rate) is not "
              "included here.\n";
        for (const auto& r : ping360) {
            nlohmann::json stages;
            md << "\n### max range " << r.range << " m (sample_period " << r.samplePeriod << "; views " << r.views
               << "; pings with an echo " << std::lround(100 * r.echoFraction) << "%)\n\n"
               << "| stage | median ms | p95 ms | mean ms |\n|---|---|---|---|\n";
            for (int k = 0; k < 5; ++k) {
                stages[kPing360Stages[k]] = {
                    {"median_ms", r.stages[k].median}, {"p95_ms", r.stages[k].p95}, {"mean_ms", r.stages[k].mean}};
                char row[128];
                std::snprintf(row, sizeof row, "| %s | %.3f | %.3f | %.3f |\n", kPing360Stages[k], r.stages[k].median,
                              r.stages[k].p95, r.stages[k].mean);
                md << row;
            }
            const bool met = r.stages[4].median <= kPing360TargetMs;
            md << "\nEnd to end median " << (met ? "meets" : "misses") << " the " << kPing360TargetMs
               << " ms target.\n";
            j["ping360"]["ranges"].push_back({{"max_range", r.range},
                                              {"sample_period", r.samplePeriod},
                                              {"views", r.views},
                                              {"echo_fraction", r.echoFraction},
                                              {"stages", stages},
                                              {"meets_target", met}});
        }
        j["ping360"]["scene"] = shownPath(msisScene);
        j["ping360"]["triangles"] = msisWorld.triangles;
        j["ping360"]["sonar_pose"] = {0, 0, 3, 0, 0, 0};
        j["ping360"]["beam"] = {{"width_deg", rad2deg(sonar::ping360Config().beamWidth)},
                                {"aperture_deg", rad2deg(sonar::ping360Config().apertureVertical)},
                                {"bins", 1200},
                                {"min_range", 0.0}};
        j["ping360"]["step_gradians"] = 1;
        j["ping360"]["pings"] = kPing360Sweeps * kGradians;
        j["ping360"]["warmup"] = kPing360Warmup;
        j["ping360"]["target"] = {{"end_to_end_median_ms", kPing360TargetMs},
                                  {"cores", 2},
                                  {"gl", "llvmpipe"},
                                  {"paper_ms_per_msis_beam_gpu", kPaperMsisBeamMs}};
        j["ping360"]["note"] = "compute time only: the daemon's motor step, 2R/c listen and line rate are not included";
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
