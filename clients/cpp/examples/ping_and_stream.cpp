// Connects to sonarsimd, renders one lockstep ping at a pose of our own,
// then takes a few streamed frames, and prints what it got.
//
//   sonarsim-client-example [tcp://127.0.0.1:4750] [FRAMES]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include <sonarsim/client.hpp>

int main(int argc, char** argv) {
    const std::string url = argc > 1 ? argv[1] : "tcp://127.0.0.1:4750";
    const int frames = argc > 2 ? std::stoi(argv[2]) : 5;
    try {
        sonarsim::Client client(url);
        std::printf("server %s, protocol %u.%u, GL %s\n", client.info().server_version().c_str(),
                    client.info().protocol_major(), client.info().protocol_minor(),
                    client.info().gl_renderer().c_str());
        for (const auto& s : client.info().sonars())
            std::printf("  sonar '%s': %u beams x %u bins, %.1f-%.1f m\n", s.name().c_str(), s.beams(), s.bins(),
                        s.min_range(), s.max_range());

        // The vehicle 5 m above the seabed, heading north-east.
        const auto frame = client.ping("", 1.0, sonarsim::pose(0, 0, 5, 0, 0, 0.785));
        const float peak = *std::max_element(frame.data.begin(), frame.data.end());
        std::printf("lockstep ping %llu: %u x %u, peak energy %.3g\n",
                    static_cast<unsigned long long>(frame.message.ping_number()), frame.beams(), frame.bins(), peak);

        client.subscribe();
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < frames; ++i) {
            const auto f = client.nextFrame();
            std::printf("stream ping %llu at t = %.3f s\n", static_cast<unsigned long long>(f.message.ping_number()),
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
        const auto stats = client.stats();
        for (const auto& s : stats.sonars())
            std::printf("'%s': %llu pings, mean %.2f ms a ping\n", s.sonar().c_str(),
                        static_cast<unsigned long long>(s.pings()), s.mean().total_ms());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "sonarsim-client-example: %s\n", e.what());
        return 1;
    }
    return 0;
}
