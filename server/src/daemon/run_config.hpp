// What one run of the daemon does: the config file (YAML) merged with the
// command line, validated. Field names match between the two.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "acoustics/material.hpp"
#include "gl/headless_context.hpp"
#include "sonar/sonar_spec.hpp"

namespace sonarsim::daemon {

// The port the daemon listens on when nothing says otherwise.
inline constexpr const char* kDefaultListen = "tcp://127.0.0.1:4750";

using sonar::SonarSpec;

// The device heads the daemon emulates (server/src/heads/).
enum class HeadKind { Ping360, Ping1D, Oculus, Nmea0183 };

// The config's `type:` for a kind, and its name in log lines.
const char* headTypeName(HeadKind kind);
const char* headLabel(HeadKind kind);

// An emulated device head, on the lines it listens on.
struct HeadSpec {
    HeadKind kind = HeadKind::Ping360;
    std::string name;  // a config file's default: the type's name
    Pose mount;        // head (FLU, angle 0 forward) in the vehicle body (FLU)
    // ping360, ping1d: udp://, serial:// or pty://; oculus: tcp:// (52100 when
    // none is given); nmea0183: any of tcp://, udp://, serial://, pty://
    std::vector<std::string> listen;
    std::string discovery;  // ping360: udp://HOST:30303: answer discovery for this head's UDP port; "" = none
    double dbMin = -100.0;  // ping360, ping1d: dB at intensity 0
    double dbMax = -20.0;   // dB at intensity 255
    // Realistic: a reply waits for the motor (a Ping360's 6 ms a gradian),
    // the echo (2R/c) and the line (10 bits a byte at `baud` on a pty; a
    // serial port paces itself). Fast: as soon as it is rendered.
    bool realisticTiming = true;
    unsigned baud = 115200;                        // the line rate a pty is paced at
    std::string model = "m750d";                   // oculus: m750d or m1200d
    std::string status = "udp://127.0.0.1:52102";  // oculus: where the status datagrams go, once a second; "" = none
    std::string sendTo;         // nmea0183: udp://HOST:PORT the sentences are also sent to (by convention port 10110)
    std::string talker = "SD";  // nmea0183: talker id
    double offset = 0.0;        // nmea0183: m, DPT offset (+ transducer to waterline, − transducer to keel)
    double rate = 1.0;          // nmea0183: Hz, sentences a second
    std::optional<double> maxRange;  // nmea0183: m, the depth sounded (DPT's maximum range); unset: the beam's
};

struct RunConfig {
    std::filesystem::path scene;
    std::vector<std::filesystem::path> resourcePaths;
    std::filesystem::path shaderDir;
    gl::Backend backend = gl::Backend::Auto;
    Pose vehiclePose;  // vehicle body (FLU) in the world (ENU)
    std::vector<SonarSpec> sonars{SonarSpec{}};
    std::vector<HeadSpec> heads;
    // The materials visuals may name: the built-ins, as the config's `materials:` changes or adds them.
    std::vector<acoustics::Material> materials = acoustics::builtinMaterials();
    // tcp://HOST:PORT, serial:///dev/ttyX?baud=N, pty:///path/to/link
    std::vector<std::string> listen{kDefaultListen};
    bool allowRemote = false;  // listening beyond the loopback must be asked for
    int clientQueue = 4;       // stream frames queued per client before the oldest is dropped
    // A shared secret a client must send in Hello before control messages
    // (protocol/README.md, Access); read from token_file so it is not on a
    // command line. Empty: no token, every client may control.
    std::filesystem::path tokenFile;
    std::string token;
    std::vector<std::filesystem::path> outputs;  // .npy and/or .png
    bool once = false;
    // --export-scene: write the scene's triangles there (output/scene_export.hpp) and exit.
    std::optional<std::filesystem::path> exportScene;

    Pose sonarPose(std::size_t i = 0) const { return vehiclePose * sonars.at(i).mount; }
};

// Reads a YAML config into `config`; relative paths in it are relative to
// the file. Throws sonar::ConfigError naming the file and the key. Values
// are range-checked by validate(), after the command line has had its say.
void loadConfigFile(const std::filesystem::path& file, RunConfig& config);

// "X,Y,Z,ROLL,PITCH,YAW" in metres and degrees (roll, pitch, yaw about the
// body's x, y, z; positive pitch in FLU points the nose down).
Pose parsePose(const std::string& text, const std::string& field);

// The token in `file`, less a trailing newline; throws sonar::ConfigError,
// prefixed with `field`, if it cannot be read, is empty or over 4096 bytes.
std::string readTokenFile(const std::filesystem::path& file, const std::string& field);

// Throws sonar::ConfigError naming the field at fault, as the YAML key
// path: "sonars[0].bins: ...".
void validate(const RunConfig& config);

}  // namespace sonarsim::daemon
