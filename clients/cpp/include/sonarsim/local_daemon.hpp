// Runs a sonarsimd on this machine for as long as the object lives: for
// tests, benchmarks and tools that need a daemon of their own.
//
//   sonarsim::LocalDaemon daemon("/usr/local/bin/sonarsimd", {"--config", "sonar.yaml"});
//   sonarsim::Client client(daemon.url());
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <sys/types.h>

namespace sonarsim {

class LocalDaemon {
public:
    // Adds --listen tcp://127.0.0.1:0 unless `args` has a --listen; returns
    // once it listens. Throws std::runtime_error if it exits first.
    LocalDaemon(const std::string& executable, std::vector<std::string> args = {});
    ~LocalDaemon();  // SIGTERM, then waits
    LocalDaemon(const LocalDaemon&) = delete;
    LocalDaemon& operator=(const LocalDaemon&) = delete;

    // The address of its first listener, from its "listening on URL" line.
    const std::string& url() const { return url_; }

private:
    pid_t pid_ = 0;
    FILE* stdout_ = nullptr;
    std::string url_;
};

}  // namespace sonarsim
