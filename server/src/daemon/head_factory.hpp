// From a config's head entry to the device head it names and the timing a
// real one of its kind takes: the one place that knows every head type.
#pragma once

#include <memory>

#include "daemon/head_session.hpp"
#include "daemon/run_config.hpp"
#include "heads/device_head.hpp"

namespace sonarsim::daemon {

// Throws std::invalid_argument for a spec validate() would refuse.
std::unique_ptr<heads::DeviceHead> makeHead(const HeadSpec& spec);

// Its kind in log lines: "Ping360", "Oculus M750d", ...
std::string headDescription(const HeadSpec& spec);

// The status datagram an Oculus head broadcasts; `connected`: the host of
// the client connected to it ("tcp://HOST:PORT", as ByteChannel::peer
// gives it), "" when none is. A host that is not IPv4 is reported as none.
std::string oculusStatus(const HeadSpec& spec, const std::string& connected = "");

// `paced`: the line is a pty, which carries bytes as fast as they come unless the daemon slows them.
HeadTiming headTiming(const HeadSpec& spec, bool paced);

}  // namespace sonarsim::daemon
