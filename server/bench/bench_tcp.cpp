// make bench, over the network: the demo FLS served by a real sonarsimd on
// the loopback, timed from a C++ client. Pose-to-frame latency (a lockstep
// PingRequest carrying a new pose, until the frame is decoded) against the
// daemon's own time for that ping, and frames per second streamed.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <sonarsim/client.hpp>
#include <sonarsim/local_daemon.hpp>

#include "bench_support.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using sonarsim::bench::summarise;

namespace {

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double streamRate(sonarsim::Client& client, sonarsim::v1::StreamMode mode, double seconds) {
    client.subscribe("", mode);
    client.nextFrame();  // the stream has started
    const auto t0 = Clock::now();
    int frames = 0;
    while (msSince(t0) < seconds * 1000.0) {
        client.nextFrame();
        ++frames;
    }
    client.unsubscribe();
    return frames / (msSince(t0) / 1000.0);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"sonarsim-bench-tcp: pose-to-frame latency and frame rate over TCP"};
    int pings = 200;
    double seconds = 3.0;
    std::string outDir = "reports/bench";
    app.add_option("--pings", pings, "lockstep pings to time");
    app.add_option("--seconds", seconds, "how long to stream in each mode");
    app.add_option("--out", outDir, "folder for tcp.json and tcp.md");
    CLI11_PARSE(app, argc, argv);

    const fs::path daemonExe = fs::read_symlink("/proc/self/exe").parent_path() / "sonarsimd";
    sonarsim::LocalDaemon daemon(daemonExe.string());
    sonarsim::Client client(daemon.url(), "sonarsim-bench-tcp");
    for (int i = 0; i < 10; ++i) client.ping();  // shaders compiled, caches warm

    std::vector<double> latency, server, overhead;
    for (int i = 0; i < pings; ++i) {
        // A new pose each ping: the vehicle turns 0.5° a ping.
        const auto pose = sonarsim::pose(0, 0, 5, 0, 0, 0.5 * i * M_PI / 180.0);
        const auto t0 = Clock::now();
        const auto frame = client.ping("", double(i), pose);
        latency.push_back(msSince(t0));
        const double own = client.stats().sonars(0).last().total_ms();
        server.push_back(own);
        overhead.push_back(latency.back() - own);
    }
    const double fastFps = streamRate(client, sonarsim::v1::STREAM_MODE_FAST, seconds);
    const double realtimeFps = streamRate(client, sonarsim::v1::STREAM_MODE_REALTIME, seconds);
    const auto& sonar = client.info().sonars(0);
    const auto lat = summarise(latency), own = summarise(server), over = summarise(overhead);

    char date[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    const std::string cpu = sonarsim::bench::cpuModel();
    const unsigned cores = std::thread::hardware_concurrency();
    nlohmann::json j = {
        {"date", date},
        {"machine", {{"cpu", cpu}, {"cores", cores}}},
        {"gl_renderer", client.info().gl_renderer()},
        {"sonar", {{"beams", sonar.beams()}, {"bins", sonar.bins()}, {"max_ping_rate_hz", sonar.max_ping_rate()}}},
        {"pings", pings},
        {"pose_to_frame_ms", {{"median", lat.median}, {"p95", lat.p95}, {"mean", lat.mean}}},
        {"daemon_ping_ms", {{"median", own.median}, {"p95", own.p95}, {"mean", own.mean}}},
        {"transport_overhead_ms", {{"median", over.median}, {"p95", over.p95}, {"mean", over.mean}}},
        {"fast_fps", fastFps},
        {"realtime_fps", realtimeFps},
        {"target", "pose-to-frame latency <= daemon ping time + 2 ms"},
        {"target_met_median", over.median <= 2.0},
        {"target_met_p95", over.p95 <= 2.0}};
    fs::create_directories(outDir);
    std::ofstream(fs::path(outDir) / "tcp.json") << j.dump(2) << "\n";

    std::ofstream md(fs::path(outDir) / "tcp.md");
    char buf[2048];
    std::snprintf(buf, sizeof buf,
                  "# TCP benchmark\n\n- date: %s\n- machine: %s, %u cores\n- GL renderer: %s\n"
                  "- demo FLS: %u beams x %u bins, f32 frames (%.0f kB), over the loopback from a C++ client\n\n"
                  "| %d lockstep pings, each at a new pose | median ms | p95 ms | mean ms |\n|---|---|---|---|\n"
                  "| pose-to-frame latency (client) | %.3f | %.3f | %.3f |\n"
                  "| the daemon's time for the ping (render, readback, binning, encode) | %.3f | %.3f | %.3f |\n"
                  "| latency less the daemon's time (transport, decode) | %.3f | %.3f | %.3f |\n\n"
                  "Target: latency <= the daemon's time + 2 ms: %s at the median, %s at p95.\n\n"
                  "| stream | frames/s |\n|---|---|\n| fast | %.1f |\n| realtime (ping rate %.1f Hz) | %.1f |\n",
                  date, cpu.c_str(), cores, client.info().gl_renderer().c_str(), sonar.beams(), sonar.bins(),
                  sonar.beams() * sonar.bins() * 4 / 1000.0, pings, lat.median, lat.p95, lat.mean, own.median, own.p95,
                  own.mean, over.median, over.p95, over.mean, over.median <= 2.0 ? "met" : "NOT met",
                  over.p95 <= 2.0 ? "met" : "NOT met", fastFps,
                  std::min(sonar.max_ping_rate(), 1500.0 / (2 * sonar.max_range())), realtimeFps);
    md << buf;
    std::cout << buf;
    return 0;
}
