// The fuzz targets: what each does with its bytes, and what counts as a
// bug. Each libFuzzer binary (fuzz_<name>.cpp) calls one of these;
// tests/fuzz/regressions_test.cpp replays the seed corpora and every
// crash found through the same functions, built by g++ without libFuzzer.
//
// A decoder's documented refusal (ProtocolError, LayoutError, ConfigError,
// ...) is caught here: bad input must get exactly that. Any other exception
// escaping, a sanitizer report, or a broken invariant (Violation) is a bug.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <unistd.h>

#include "daemon/run_config.hpp"
#include "heads/oculus/oculus_head.hpp"
#include "heads/ping1d/ping1d_head.hpp"
#include "heads/ping360/ping360_head.hpp"
#include "native/native_codec.hpp"
#include "scene/scene_error.hpp"
#include "scene/sdf_world.hpp"
#include "sonar/presets.hpp"
#include "sonar/sonar_kind.hpp"
#include "sonarsim_protocol/framing.hpp"

namespace sonarsim::fuzz {

// An invariant of a decoder that bytes broke.
class Violation : public std::logic_error {
public:
    using std::logic_error::logic_error;
};

inline void require(bool ok, const std::string& what) {
    if (!ok) throw Violation(what);
}

// `bytes` in pieces of `chunk` bytes (0: all at once), as a socket may deliver them.
template <typename Feed>
void inChunks(std::string_view bytes, std::size_t chunk, Feed&& feed) {
    if (chunk == 0) chunk = bytes.size() + 1;
    for (std::size_t at = 0; at < bytes.size(); at += chunk) feed(bytes.substr(at, chunk));
}

// A file of this process's own scratch folder, holding `text`: the loaders take paths.
inline std::filesystem::path scratchFile(const std::string& name, std::string_view text) {
    struct Folder {
        std::filesystem::path path =
            std::filesystem::temp_directory_path() / ("sonarsim-fuzz-" + std::to_string(::getpid()));
        Folder() { std::filesystem::create_directories(path); }
        ~Folder() { std::filesystem::remove_all(path); }
    };
    static const Folder folder;
    const auto file = folder.path / name;
    std::ofstream(file, std::ios::binary | std::ios::trunc).write(text.data(), std::streamsize(text.size()));
    return file;
}

// ---- native framing (protocol/cpp) and the server's envelope decoding (native/)

// What a decoder made of a stream: each frame's payload, or the code of its error.
using Outcome = std::vector<std::variant<std::string, int>>;

template <typename Decoder>
Outcome decodeStream(std::string_view bytes, std::uint32_t maxPayload, std::size_t chunk, bool stopAtError) {
    Decoder decoder(maxPayload);
    Outcome out;
    bool stopped = false;
    inChunks(bytes, chunk, [&](std::string_view piece) {
        if (stopped) return;
        decoder.feed(piece.data(), piece.size());
        for (;;) {
            try {
                auto payload = decoder.next();
                if (!payload) return;
                out.emplace_back(std::move(*payload));
            } catch (const protocol::ProtocolError& e) {
                out.emplace_back(int(e.code()));
                // A TCP stream that lost sync is closed (daemon/session.cpp); a serial line resyncs.
                if (stopAtError) {
                    stopped = true;
                    return;
                }
            }
        }
    });
    return out;
}

// The sonars a SetConfig may meet: one of each kind, as a config file's `type:` alone makes them.
inline const std::vector<sonar::SonarSpec>& baseSpecs() {
    static const std::vector<sonar::SonarSpec> specs = [] {
        std::vector<sonar::SonarSpec> all;
        for (const sonar::SonarKind* kind : sonar::sonarKinds()) all.push_back(kind->defaults());
        return all;
    }();
    return specs;
}

// Equal but for rounding: fromMessage renormalises the quaternion.
inline bool samePose(const protocol::v1::Pose3& a, const protocol::v1::Pose3& b) {
    const auto near = [](double x, double y) { return std::abs(x - y) <= 1e-9 * std::max(1.0, std::abs(y)); };
    const auto &p = a.position(), &q = b.position();
    const auto &r = a.orientation(), &o = b.orientation();
    return near(p.x(), q.x()) && near(p.y(), q.y()) && near(p.z(), q.z()) && near(r.w(), o.w()) && near(r.x(), o.x()) &&
           near(r.y(), o.y()) && near(r.z(), o.z());
}

// What the server does with one payload (daemon/server.cpp): InvalidMessage is its only refusal.
inline void serveEnvelope(const std::string& payload) {
    namespace v1 = protocol::v1;
    v1::Envelope m;
    try {
        m = protocol::parseEnvelope(payload);
    } catch (const protocol::ProtocolError&) {
        return;
    }
    const v1::Envelope again =
        protocol::parseEnvelope(protocol::checkFrame(protocol::encodeFrame(m), protocol::kClientMaxPayload));
    require(again.SerializeAsString() == m.SerializeAsString(), "an Envelope changed through encodeFrame");
    try {
        switch (m.body_case()) {
            case v1::Envelope::kSetConfig:
                for (const auto& spec : baseSpecs()) {
                    try {
                        const sonar::SonarSpec applied = native::applyConfig(spec, m.set_config().config());
                        // What get_config then reports, sent back, is taken unchanged.
                        const v1::SonarConfig reported = native::toMessage(applied);
                        v1::SonarConfig echoed = native::toMessage(native::applyConfig(applied, reported));
                        require(samePose(echoed.mount(), reported.mount()),
                                "a SonarConfig sent back as reported moved the sonar");
                        v1::SonarConfig unmounted = reported;
                        echoed.clear_mount();
                        unmounted.clear_mount();
                        require(echoed.SerializeAsString() == unmounted.SerializeAsString(),
                                "a SonarConfig sent back as reported changed the sonar");
                    } catch (const native::InvalidMessage&) {}
                }
                return;
            case v1::Envelope::kPose:
                if (m.pose().has_mount()) native::fromMessage(m.pose().mount(), "mount");
                if (m.pose().has_vehicle()) native::fromMessage(m.pose().vehicle(), "vehicle");
                return;
            case v1::Envelope::kPingRequest:
                if (m.ping_request().has_vehicle()) native::fromMessage(m.ping_request().vehicle(), "vehicle");
                return;
            default:
                return;
        }
    } catch (const native::InvalidMessage&) {}
}

// Input: a TCP byte stream, taken also as a serial line.
inline void nativeFraming(std::string_view bytes) {
    const std::string cobs = protocol::cobsEncode(bytes);
    require(cobs.find('\0') == std::string::npos, "COBS output holds a zero byte");
    require(protocol::cobsDecode(cobs) == bytes, "COBS decoding lost or changed bytes");

    for (const std::uint32_t limit : {protocol::kServerMaxPayload, protocol::kClientMaxPayload}) {
        const Outcome tcp = decodeStream<protocol::StreamDecoder>(bytes, limit, 0, true);
        require(decodeStream<protocol::StreamDecoder>(bytes, limit, 1, true) == tcp,
                "TCP framing depends on how the bytes were split");
        const Outcome serial = decodeStream<protocol::SerialDecoder>(bytes, limit, 0, false);
        require(decodeStream<protocol::SerialDecoder>(bytes, limit, 1, false) == serial,
                "serial framing depends on how the bytes were split");
        if (limit != protocol::kServerMaxPayload) continue;
        for (const Outcome* o : {&tcp, &serial})
            for (const auto& item : *o)
                if (const auto* payload = std::get_if<std::string>(&item)) serveEnvelope(*payload);
    }
}

// ---- the Ping protocol (heads/ping, heads/ping360, heads/ping1d)

// Decodes `payload` as T; a decoded message re-encodes to bytes that decode to the same.
template <typename T>
void roundTrip(const std::string& payload) {
    std::string once;
    try {
        once = T::decode(payload).encode();
    } catch (const heads::ping::LayoutError&) {
        return;
    } catch (const std::length_error&) {  // device_data beyond 1200 samples: encode() refuses to send it
        return;
    }
    require(T::decode(once).encode() == once, "a Ping payload re-encodes differently");
}

inline void decodeEveryLayout(const std::string& p) {
    namespace p360 = heads::ping360;
    namespace p1d = heads::ping1d;
    roundTrip<heads::ping::Ack>(p);
    roundTrip<heads::ping::Nack>(p);
    roundTrip<heads::ping::DeviceInformation>(p);
    roundTrip<heads::ping::ProtocolVersion>(p);
    roundTrip<heads::ping::GeneralRequest>(p);
    roundTrip<p360::SetDeviceId>(p);
    roundTrip<p360::DeviceData>(p);
    roundTrip<p360::AutoDeviceData>(p);
    roundTrip<p360::Reset>(p);
    roundTrip<p360::Transducer>(p);
    roundTrip<p360::AutoTransmit>(p);
    roundTrip<p360::MotorOff>(p);
    roundTrip<p1d::SetDeviceId>(p);
    roundTrip<p1d::SetSpeedOfSound>(p);
    roundTrip<p1d::SetPingInterval>(p);
    roundTrip<p1d::ContinuousStart>(p);
    roundTrip<p1d::GainSetting>(p);
    roundTrip<p1d::SetRange>(p);
    roundTrip<p1d::GotoBootloader>(p);
    roundTrip<p1d::FirmwareVersion>(p);
    roundTrip<p1d::GeneralInfo>(p);
    roundTrip<p1d::DistanceSimple>(p);
    roundTrip<p1d::Distance>(p);
    roundTrip<p1d::Profile>(p);
}

struct PingParse {
    std::vector<heads::ping::Message> messages;
    heads::ping::Parser::Counters counters;
    bool operator==(const PingParse& o) const {
        if (messages.size() != o.messages.size()) return false;
        for (std::size_t i = 0; i < messages.size(); ++i)
            if (heads::ping::encode(messages[i]) != heads::ping::encode(o.messages[i])) return false;
        return counters.junkBytes == o.counters.junkBytes && counters.badChecksums == o.counters.badChecksums &&
               counters.overlong == o.counters.overlong && counters.autobaudRuns == o.counters.autobaudRuns;
    }
};

inline PingParse parsePing(std::string_view bytes, std::size_t maxPayload, std::size_t chunk) {
    heads::ping::Parser parser(maxPayload);
    PingParse out;
    inChunks(bytes, chunk, [&](std::string_view piece) {
        parser.feed(piece.data(), piece.size());
        while (auto m = parser.next()) out.messages.push_back(std::move(*m));
    });
    out.counters = parser.counters();
    return out;
}

// Input: one byte, the size of the pieces the rest comes in (0: at once); the rest, a serial byte stream.
inline void pingProtocol(std::string_view in) {
    if (in.empty()) return;
    const std::size_t chunk = std::uint8_t(in[0]);
    const std::string_view bytes = in.substr(1);
    for (const std::size_t limit : {heads::ping360::kMaxPayload, heads::ping1d::kMaxPayload}) {
        const PingParse whole = parsePing(bytes, limit, 0);
        require(parsePing(bytes, limit, chunk) == whole, "Ping parsing depends on how the bytes were split");
        for (const auto& m : whole.messages) {
            const std::string frame = heads::ping::encode(m);
            const PingParse again = parsePing(frame, limit, 0);
            require(again.messages.size() == 1 && again.counters.junkBytes == 0 &&
                        heads::ping::encode(again.messages[0]) == frame,
                    "a parsed Ping frame does not re-encode to one frame");
            decodeEveryLayout(m.payload);
        }
    }
}

// ---- the emulated heads: any bytes in, whole messages out, never an exception

// A frame of the order's shape; `echo` picks its samples (0 mod 8: no echo at all).
inline sonar::SonarFrame frameFor(const heads::PingOrder& order, std::uint8_t echo) {
    const auto& fan = order.fan;
    sonar::SonarFrame f;
    f.soundSpeed = fan.soundSpeed;
    f.frequency = fan.frequency;
    f.binLength = (fan.maxRange - fan.minRange) / fan.bins;
    for (int b = 0; b < fan.beams; ++b)
        f.beamAzimuths.push_back(float(fan.beams == 1 ? 0.0 : fan.fovHorizontal * (b / (fan.beams - 1.0) - 0.5)));
    for (int k = 0; k < fan.bins; ++k) f.binRanges.push_back(float(fan.minRange + (k + 0.5) * f.binLength));
    f.data.assign(std::size_t(fan.beams) * std::size_t(fan.bins), 0.0f);
    if (echo % 8 != 0) {
        const std::size_t peak = (std::size_t(echo) * 7) % std::size_t(fan.bins);
        for (int b = 0; b < fan.beams; ++b) {
            float* beam = f.data.data() + std::size_t(b) * std::size_t(fan.bins);
            for (std::size_t k = 0; k < std::size_t(fan.bins); ++k) beam[k] = 1e-12f * float(k % 5);
            beam[peak] = float(std::pow(10.0, -double(echo % 8)));
        }
    }
    return f;
}

// Every message of a Ping head's reaction is one whole, well-formed Ping frame.
inline void requirePingFrames(const heads::Reaction& r) {
    for (const auto& m : r.messages) {
        const PingParse p = parsePing(m, 0xFFFF, 0);
        require(p.messages.size() == 1 && p.counters.junkBytes == 0, "a Ping head sent a malformed frame");
    }
}

// Feeds `bytes` to `head` in pieces of `chunk` and answers each order at once with
// frameFor(order, echo), and a stream's next orders too, up to `frames` frames a piece.
template <typename Check>
void driveHead(heads::DeviceHead& head, std::string_view bytes, std::size_t chunk, std::uint8_t echo, int frames,
               Check&& check) {
    check(head.start());
    inChunks(bytes, chunk, [&](std::string_view piece) {
        heads::Reaction r = head.receive(piece);
        check(r);
        for (int answered = 0; r.ping && answered < frames; ++answered) {
            r = head.onFrame(frameFor(*r.ping, echo));
            check(r);
        }
    });
    head.onLineLost();
}

// Input: two bytes (the size of the pieces, and `echo`: frameFor's samples, and up to 1 + echo / 64
// frames a piece), then the host's bytes.
inline void ping360Head(std::string_view in) {
    if (in.size() < 2) return;
    heads::ping360::Ping360Head head(sonar::beamConfig(sonar::ping360Config()), -100.0, -20.0);
    const std::uint8_t echo = std::uint8_t(in[1]);
    driveHead(head, in.substr(2), std::uint8_t(in[0]), echo, 1 + echo / 64, requirePingFrames);
}

// Input: as ping360Head's.
inline void ping1dHead(std::string_view in) {
    if (in.size() < 2) return;
    heads::ping1d::Ping1DHead head(sonar::echoSounderBeam(), -100.0, -20.0);
    const std::uint8_t echo = std::uint8_t(in[1]);
    driveHead(head, in.substr(2), std::uint8_t(in[0]), echo, 1 + echo / 64, requirePingFrames);
}

// ---- the Oculus (heads/oculus)

inline std::vector<std::string> parseOculus(std::string_view bytes, std::size_t chunk) {
    heads::oculus::Parser parser(heads::oculus::OculusHead::kMaxHostPayload);
    std::vector<std::string> out;
    inChunks(bytes, chunk, [&](std::string_view piece) {
        parser.feed(piece.data(), piece.size());
        while (auto m = parser.next()) out.push_back(std::move(*m));
    });
    return out;
}

// Input: as ping360Head's, but the echo byte's lowest bit picks the model, and frames are
// rendered only when its top bit is set (an Oculus frame is up to 512 × 1000 samples).
inline void oculus(std::string_view in) {
    namespace oc = heads::oculus;
    if (in.size() < 2) return;
    const std::string_view bytes = in.substr(2);
    const auto messages = parseOculus(bytes, 0);
    require(parseOculus(bytes, std::uint8_t(in[0])) == messages, "Oculus parsing depends on how the bytes were split");
    for (const auto& m : messages) {
        try {
            require(oc::SimpleFire::decode(m).encode() == m, "a SimpleFire re-encodes differently");
        } catch (const oc::LayoutError&) {}
        try {
            oc::SimplePingResult::decode(m);
        } catch (const oc::LayoutError&) {}
        try {
            oc::StatusMessage::decode(m);
        } catch (const oc::LayoutError&) {}
    }
    const std::uint8_t echo = std::uint8_t(in[1]);
    oc::OculusHead head(echo & 1 ? oc::Model::M1200d : oc::Model::M750d);
    const int frames = echo & 0x80 ? 1 + ((echo >> 5) & 3) : 0;
    driveHead(head, bytes, std::uint8_t(in[0]), echo, frames, [](const heads::Reaction& r) {
        for (const auto& answer : r.messages) {
            const auto result = oc::SimplePingResult::decode(answer);  // a LayoutError here is a bug
            require(result.samples.size() == std::size_t(result.nRanges) * result.nBeams * result.bytesPerSample(),
                    "a SimplePingResult's image does not fit its nRanges × nBeams");
        }
    });
}

// ---- the config loader (daemon/run_config): ConfigError is the only refusal

// Input: a YAML config file.
inline void runConfig(std::string_view text) {
    const auto file = scratchFile("sonar.yaml", text);
    daemon::RunConfig config;
    try {
        daemon::loadConfigFile(file, config);
        daemon::validate(config);
    } catch (const sonar::ConfigError&) {
        return;
    }
    // A config that validates starts: each of its heads can be built.
    for (const auto& head : config.heads) head.kind->make(head);
}

// ---- the scene loader (scene/sdf_world): SceneError is the only refusal

// Input: an SDF file. No GL: a Scene is an OSG graph, rendered later.
inline void sdfWorld(std::string_view text) {
    const auto file = scratchFile("world.sdf", text);
    try {
        const scene::Scene s = scene::loadSdfWorld(file, scene::ResourceResolver());
        require(s.root && s.root->getNumChildren() == s.visuals, "a Scene's visuals are not its root's children");
    } catch (const scene::SceneError&) {}
}

}  // namespace sonarsim::fuzz
