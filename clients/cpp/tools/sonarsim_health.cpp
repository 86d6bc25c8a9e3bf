// Asks a daemon whether it serves: connects, says Hello, asks for Stats and
// prints what it was told. Exit 0 when it answered, 1 otherwise. The Docker
// image's HEALTHCHECK (docker/service.sh), which then needs no Python.
//
//   sonarsim-health tcp://HOST:PORT
#include <cstdio>
#include <exception>
#include <string>

#include <sonarsim/client.hpp>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s tcp://HOST:PORT\n", argv[0]);
        return 2;
    }
    try {
        sonarsim::Client client(argv[1], "sonarsim-health");
        const auto& info = client.info();
        const auto stats = client.stats();
        std::printf("server %s: sonarsim %s, protocol %u.%u\nGL renderer: %s\nscene: %s\n", argv[1],
                    info.server_version().c_str(), info.protocol_major(), info.protocol_minor(),
                    info.gl_renderer().c_str(), info.scene().c_str());
        std::printf("up %.1f s, %u connections, %u sonars\n", stats.uptime(), unsigned(stats.connections()),
                    unsigned(info.sonars_size()));
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "sonarsim-health: %s: %s\n", argv[1], e.what());
        return 1;
    }
}
