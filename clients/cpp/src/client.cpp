#include "sonarsim/client.hpp"

#include <cmath>
#include <cstring>

#include <asio.hpp>

#include "sonarsim_protocol/framing.hpp"

namespace sonarsim {

struct Client::Connection {
    asio::io_context io;
    asio::ip::tcp::socket socket{io};
    protocol::StreamDecoder decoder{protocol::kClientMaxPayload};
};

v1::Pose3 pose(double x, double y, double z, double roll, double pitch, double yaw) {
    v1::Pose3 p;
    p.mutable_position()->set_x(x);
    p.mutable_position()->set_y(y);
    p.mutable_position()->set_z(z);
    // ZYX (yaw, pitch, roll) Euler angles to a quaternion.
    const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
    const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
    const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
    auto& q = *p.mutable_orientation();
    q.set_w(cr * cp * cy + sr * sp * sy);
    q.set_x(sr * cp * cy - cr * sp * sy);
    q.set_y(cr * sp * cy + sr * cp * sy);
    q.set_z(cr * cp * sy - sr * sp * cy);
    return p;
}

Client::Client(const std::string& url, const std::string& name, const std::string& token)
    : connection_(std::make_unique<Connection>()) {
    const std::string scheme = "tcp://";
    const auto colon = url.rfind(':');
    if (url.rfind(scheme, 0) != 0 || colon == std::string::npos || colon < scheme.size())
        throw std::invalid_argument("'" + url + "': expected tcp://HOST:PORT");
    std::string host = url.substr(scheme.size(), colon - scheme.size());
    if (host.size() > 1 && host.front() == '[') host = host.substr(1, host.size() - 2);
    asio::ip::tcp::resolver resolver(connection_->io);
    asio::connect(connection_->socket, resolver.resolve(host, url.substr(colon + 1)));
    connection_->socket.set_option(asio::ip::tcp::no_delay(true));
    v1::Envelope hello;
    hello.mutable_hello()->set_protocol_major(v1::PROTOCOL_MAJOR);
    hello.mutable_hello()->set_protocol_minor(protocol::kProtocolMinor);
    hello.mutable_hello()->set_client_name(name);
    hello.mutable_hello()->set_token(token);
    info_ = request(hello, v1::Envelope::kServerInfo).server_info();
}

Client::~Client() = default;

void Client::sendMessage(const v1::Envelope& message) {
    asio::write(connection_->socket, asio::buffer(protocol::encodeFrame(message)));
}

v1::Envelope Client::receive() {
    auto& c = *connection_;
    for (;;) {
        if (auto payload = c.decoder.next()) return protocol::parseEnvelope(*payload);
        char buffer[64 * 1024];
        const std::size_t n = c.socket.read_some(asio::buffer(buffer));
        c.decoder.feed(buffer, n);
    }
}

v1::Envelope Client::request(v1::Envelope message, v1::Envelope::BodyCase expected) {
    const std::uint64_t id = nextRequest_++;
    message.set_request_id(id);
    sendMessage(message);
    for (;;) {
        v1::Envelope reply = receive();
        if (reply.request_id() != id) {
            if (reply.request_id() == 0 && reply.has_sonar_frame())
                streamed_.push_back(std::move(reply));
            else if (reply.request_id() == 0 && reply.has_error())
                throw ServerError(reply.error().code(), reply.error().text());
            // Else a reply to a request that threw before it came: stale.
            continue;
        }
        if (reply.has_error()) throw ServerError(reply.error().code(), reply.error().text());
        if (reply.body_case() != expected)
            throw std::runtime_error("unexpected reply to request " + std::to_string(id));
        return reply;
    }
}

v1::SonarConfig Client::config(const std::string& sonar) {
    v1::Envelope m;
    m.mutable_get_config()->set_sonar(sonar);
    return request(m, v1::Envelope::kSonarConfig).sonar_config();
}

v1::SonarConfig Client::configure(const v1::SonarConfig& update) {
    v1::Envelope m;
    *m.mutable_set_config()->mutable_config() = update;
    return request(m, v1::Envelope::kSonarConfig).sonar_config();
}

void Client::setPose(const v1::Pose3& vehicle, double stamp) {
    v1::Envelope m;
    m.mutable_pose()->set_stamp(stamp);
    *m.mutable_pose()->mutable_vehicle() = vehicle;
    sendMessage(m);
}

Frame Client::ping(const std::string& sonar, double stamp, const std::optional<v1::Pose3>& vehicle) {
    v1::Envelope m;
    auto& r = *m.mutable_ping_request();
    r.set_sonar(sonar);
    r.set_stamp(stamp);
    if (vehicle) *r.mutable_vehicle() = *vehicle;
    v1::Envelope reply = request(m, v1::Envelope::kSonarFrame);
    Frame f{std::move(*reply.mutable_sonar_frame()), {}};
    f.data = decodeSamples(f.message);
    return f;
}

void Client::subscribe(const std::string& sonar, v1::StreamMode mode, double rate) {
    v1::Envelope m;
    m.mutable_subscribe()->set_sonar(sonar);
    m.mutable_subscribe()->set_mode(mode);
    m.mutable_subscribe()->set_rate(rate);
    sendMessage(m);
}

void Client::unsubscribe(const std::string& sonar) {
    v1::Envelope m;
    m.mutable_unsubscribe()->set_sonar(sonar);
    sendMessage(m);
}

Frame Client::nextFrame() {
    v1::Envelope e;
    if (!streamed_.empty()) {
        e = std::move(streamed_.front());
        streamed_.pop_front();
    } else {
        for (e = receive(); !e.has_sonar_frame(); e = receive())
            if (e.has_error()) throw ServerError(e.error().code(), e.error().text());
    }
    Frame f{std::move(*e.mutable_sonar_frame()), {}};
    f.data = decodeSamples(f.message);
    return f;
}

v1::Stats Client::stats() {
    v1::Envelope m;
    m.mutable_get_stats();
    return request(m, v1::Envelope::kStats).stats();
}

std::vector<float> decodeSamples(const v1::SonarFrame& f) {
    const std::size_t n = std::size_t(f.beams()) * f.bins();
    const std::string& d = f.data();
    std::vector<float> out(n, 0.0f);
    const bool f32 = f.dtype() == v1::DATA_TYPE_F32 || f.dtype() == v1::DATA_TYPE_F32_DB;
    const std::size_t width = f32 ? 4 : f.dtype() == v1::DATA_TYPE_U16 ? 2 : 1;
    if (d.size() != n * width)
        throw std::runtime_error("frame data has " + std::to_string(d.size()) + " bytes, expected " +
                                 std::to_string(n * width));
    if (width == 4) {
        std::memcpy(out.data(), d.data(), d.size());
        // dB at or below db_min is no echo, as code 0 is.
        if (f.dtype() == v1::DATA_TYPE_F32_DB)
            for (float& v : out) v = v > f.db_min() ? float(std::pow(10.0, v / 10.0)) : 0.0f;
        return out;
    }
    const double top = width == 2 ? 65535.0 : 255.0;
    for (std::size_t i = 0; i < n; ++i) {
        const unsigned code = width == 2 ? unsigned(std::uint8_t(d[2 * i])) | unsigned(std::uint8_t(d[2 * i + 1])) << 8
                                         : unsigned(std::uint8_t(d[i]));
        if (code == 0) continue;
        const double db = f.db_min() + code / top * (f.db_max() - f.db_min());
        out[i] = float(std::pow(10.0, db / 10.0));
    }
    return out;
}

}  // namespace sonarsim
