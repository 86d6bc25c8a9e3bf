// The command line of sonarsimd: flags override the config file.
#pragma once

#include "daemon/run_config.hpp"

namespace sonarsim::daemon {

// Returns the merged, validated configuration. CLI11's --help and parse
// errors exit through `exitCode` (set to >= 0 when the caller should exit).
RunConfig parseCommandLine(int argc, char** argv, int& exitCode);

}  // namespace sonarsim::daemon
