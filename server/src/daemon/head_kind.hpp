// What the daemon knows of one kind of emulated device head: its own config
// keys, the lines it is served on, the device head it makes, how a real one
// times its replies, and the endpoints it serves besides its lines (a status
// beacon, discovery, a stream it sends). Each kind is one HeadKind in
// daemon/head_kinds/, registered in head_kinds.cpp; nothing else names one.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <asio.hpp>
#include <yaml-cpp/yaml.h>

#include "daemon/head_session.hpp"
#include "geometry/pose.hpp"
#include "heads/device_head.hpp"
#include "io/listeners.hpp"

namespace sonarsim::daemon {

class HeadKind;
class Server;

// A kind's own config values; each kind derives its own.
struct HeadOptions {
    virtual ~HeadOptions() = default;
};

// An emulated device head, on the lines it listens on.
struct HeadSpec {
    const HeadKind* kind = nullptr;  // the config's `type:`
    std::string name;                // a config file's default: the type's name
    Pose mount;                      // head (FLU, angle 0 forward) in the vehicle body (FLU)
    std::vector<std::string> listen;
    // Realistic: a reply waits for the motor, the echo (2R/c) and the line
    // (10 bits a byte at `baud` on a pty; a serial port paces itself). Fast:
    // as soon as it is rendered.
    bool realisticTiming = true;
    unsigned baud = 115200;                // the line rate a pty is paced at
    std::shared_ptr<HeadOptions> options;  // the kind's (HeadKind::defaults, then its keys)

    template <typename T>
    const T& optionsAs() const {
        return dynamic_cast<const T&>(*options);
    }
};

// Where a kind opens its extra endpoints, for as long as the daemon runs.
struct HeadServing {
    asio::io_context& io;
    Server& server;
    std::size_t index;                                      // the head's, in the config's heads
    std::string label;                                      // "head 'NAME' (KIND)", for log lines
    std::vector<std::unique_ptr<io::Listener>>& listeners;  // kept open
    std::vector<std::shared_ptr<void>>& keep;               // anything else kept alive
};

class HeadKind {
public:
    virtual ~HeadKind() = default;
    virtual const char* type() const = 0;   // the config's `type:`
    virtual const char* label() const = 0;  // its name in messages: "Ping360"
    // "a" or "an", before the label.
    virtual const char* article() const { return "a"; }
    // Its own config keys, beyond those every head has; readKey takes each.
    virtual std::vector<std::string> keys() const { return {}; }
    virtual std::shared_ptr<HeadOptions> defaults() const = 0;
    virtual void readKey(HeadOptions& options, const std::string& key, const YAML::Node& value,
                         const std::string& field) const;
    // The lines a config that names none gets.
    virtual std::vector<std::string> defaultListen() const { return {}; }
    // Throws sonar::ConfigError, naming `at` + its key, for a line it is not
    // served on or a value of its own out of range.
    virtual void validate(const HeadSpec& spec, const std::string& at, bool allowRemote) const = 0;
    virtual std::unique_ptr<heads::DeviceHead> make(const HeadSpec& spec) const = 0;
    // Its kind in log lines: "Ping360", "Oculus M750d".
    virtual std::string describe(const HeadSpec&) const { return label(); }
    // s a radian a real one's head takes to turn before a ping (realistic timing).
    virtual double turnTime(const HeadSpec&) const { return 0.0; }
    // Opens what it serves besides its lines.
    virtual void serve(const HeadSpec&, HeadServing&) const {}
};

// Every kind, in the order messages list them.
const std::vector<const HeadKind*>& headKinds();
// The kind of `type:`; throws sonar::ConfigError naming `field` and the types there are.
const HeadKind& headKind(const std::string& type, const std::string& field);

// The timing a real head of the spec's kind takes; `paced`: the line is a
// pty, which carries bytes as fast as they come unless the daemon slows them.
HeadTiming headTiming(const HeadSpec& spec, bool paced);

}  // namespace sonarsim::daemon
