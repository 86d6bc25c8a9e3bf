#include "sonarsim/local_daemon.hpp"

#include <algorithm>
#include <stdexcept>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace sonarsim {

LocalDaemon::LocalDaemon(const std::string& executable, std::vector<std::string> args) {
    if (std::find(args.begin(), args.end(), "--listen") == args.end()) {
        args.push_back("--listen");
        args.push_back("tcp://127.0.0.1:0");
    }
    std::vector<char*> argv{const_cast<char*>(executable.c_str())};
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);

    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("LocalDaemon: no pipe");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, out[0]);
    const int failed = posix_spawn(&pid_, executable.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(out[1]);
    if (failed) {
        close(out[0]);
        throw std::runtime_error("LocalDaemon: cannot run " + executable);
    }
    stdout_ = fdopen(out[0], "r");
    const std::string prefix = "listening on ";
    char line[1024];
    while (std::fgets(line, sizeof line, stdout_)) {
        std::string text(line);
        text.erase(text.find_last_not_of("\r\n") + 1);
        if (text.rfind(prefix, 0) == 0) {
            url_ = text.substr(prefix.size());
            return;
        }
    }
    int status = 0;
    waitpid(pid_, &status, 0);
    std::fclose(stdout_);
    throw std::runtime_error("LocalDaemon: " + executable + " exited before it listened (see its stderr)");
}

LocalDaemon::~LocalDaemon() {
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    std::fclose(stdout_);
}

}  // namespace sonarsim
