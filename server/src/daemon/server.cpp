#include "daemon/server.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include "native/native_codec.hpp"
#include "sonar/sonar_kind.hpp"

namespace sonarsim::daemon {

using Clock = std::chrono::steady_clock;

namespace {

void addTimes(v1::StageTimes& sum, const v1::StageTimes& t) {
    sum.set_render_ms(sum.render_ms() + t.render_ms());
    sum.set_readback_ms(sum.readback_ms() + t.readback_ms());
    sum.set_binning_ms(sum.binning_ms() + t.binning_ms());
    sum.set_encode_ms(sum.encode_ms() + t.encode_ms());
    sum.set_total_ms(sum.total_ms() + t.total_ms());
}

v1::StageTimes scaled(v1::StageTimes t, double k) {
    t.set_render_ms(t.render_ms() * k);
    t.set_readback_ms(t.readback_ms() * k);
    t.set_binning_ms(t.binning_ms() * k);
    t.set_encode_ms(t.encode_ms() * k);
    t.set_total_ms(t.total_ms() * k);
    return t;
}

const char* bodyName(v1::Envelope::BodyCase body) {
    const auto* field = v1::Envelope::descriptor()->FindFieldByNumber(int(body));
    return field ? field->message_type()->name().c_str() : "?";
}

// Time depends on the token's length only: not on the guess, nor on where it goes wrong.
bool tokenMatches(const std::string& expected, const std::string& given) {
    unsigned diff = expected.size() != given.size();
    for (std::size_t i = 0; i < expected.size(); ++i)
        diff |= unsigned(std::uint8_t(expected[i]) ^ std::uint8_t(i < given.size() ? given[i] : 0));
    return diff == 0;
}

// How long a line waits after its n-th wrong token in a row before it takes
// another: 1 s, doubling to 64 s, so guessing over a line is slow.
std::chrono::milliseconds wrongTokenPause(int n) { return std::chrono::seconds(1 << std::min(n - 1, 6)); }

// What changes the sonars, the pose or how fast a sonar pings: behind the
// token, where there is one. The rest observes (protocol/README.md, Access).
const char* controlName(const v1::Envelope& m) {
    switch (m.body_case()) {
        case v1::Envelope::kSetConfig:
            return "SetConfig";
        case v1::Envelope::kPose:
            return "Pose";
        case v1::Envelope::kPingRequest:
            return "PingRequest";
        case v1::Envelope::kSubscribe:
            return m.subscribe().mode() == v1::STREAM_MODE_FAST ? "Subscribe FAST" : nullptr;
        default:
            return nullptr;
    }
}

}  // namespace

Server::Server(asio::io_context& io, const RunConfig& config, std::string glRenderer)
    : io_(io), config_(config), glRenderer_(std::move(glRenderer)) {
    for (const auto& spec : config.sonars) sonars_.push_back(SonarState{spec, 0, 0, {}, {}});
}

void Server::accept(std::unique_ptr<io::ByteChannel> channel) {
    if (stopping_) return channel->close();
    auto session = std::make_shared<Session>(nextSession_++, std::move(channel), *this, config_.clientQueue);
    ++accepted_;
    sessions_[session->id()] = session;
    session->start();
}

void Server::acceptHead(std::unique_ptr<io::ByteChannel> channel, std::size_t head, bool paced) {
    if (stopping_) return channel->close();
    const HeadSpec& spec = config_.heads.at(head);
    auto session = std::make_shared<HeadSession>(
        nextSession_++, std::move(channel), spec.kind->make(spec), headTiming(spec, paced),
        [this, head](std::uint64_t id, std::uint64_t order, const sonar::FlsConfig& fan, double azimuth) {
            renderer_->requestHeadPing(id, order, head, fan, azimuth);
        },
        io_);
    session->onClosed = [this](std::uint64_t id) { heads_.erase(id); };
    heads_[session->id()] = HeadLine{head, session};
    session->start();
}

void Server::remove(std::uint64_t id) {
    const auto it = sessions_.find(id);
    if (it == sessions_.end()) return;
    const auto subscribed = it->second->subscriptions;
    sessions_.erase(it);
    for (const auto& [sonar, sub] : subscribed) updateDemand(sonar);
}

void Server::stop(std::chrono::seconds deadline) {
    stopping_ = true;
    const auto sessions = sessions_;  // a session that ends at once leaves sessions_
    for (const auto& [id, session] : sessions) session->stop(deadline);
    const auto heads = heads_;  // as sessions_: a head that closes leaves heads_
    for (const auto& [id, line] : heads) line.session->stop(deadline);
}

std::size_t Server::connections() const {
    const auto connected = [](const auto& s) { return !s.second->isLine(); };
    const auto headConnected = [](const auto& h) { return !h.second.session->isLine(); };
    return std::size_t(std::count_if(sessions_.begin(), sessions_.end(), connected) +
                       std::count_if(heads_.begin(), heads_.end(), headConnected));
}

std::string Server::headClient(std::size_t head) const {
    for (auto it = heads_.rbegin(); it != heads_.rend(); ++it)
        if (it->second.head == head && !it->second.session->isLine()) return it->second.session->peer();
    return "";
}

std::optional<std::size_t> Server::sonarNamed(Session& session, std::uint64_t requestId, const std::string& name) {
    if (name.empty()) return 0;
    for (std::size_t i = 0; i < sonars_.size(); ++i)
        if (sonars_[i].spec.name == name) return i;
    std::string known;
    for (const auto& s : sonars_) known += (known.empty() ? "" : ", ") + s.spec.name;
    session.sendError(requestId, v1::ERROR_CODE_UNKNOWN_SONAR,
                      "no sonar named '" + name + "' (this server has: " + known + ")");
    return std::nullopt;
}

void Server::updateDemand(std::size_t sonar) {
    Demand d;
    bool realtime = false;
    double wanted = 0.0;  // the highest rate a realtime subscriber asks for; inf = uncapped
    for (const auto& [id, session] : sessions_) {
        const auto it = session->subscriptions.find(sonar);
        if (it == session->subscriptions.end()) continue;
        if (it->second.mode == v1::STREAM_MODE_FAST)
            d.fast = true;
        else {
            realtime = true;
            wanted = std::max(wanted, it->second.rate > 0 ? it->second.rate : std::numeric_limits<double>::infinity());
        }
    }
    if (realtime) d.rate = std::min(sonars_[sonar].spec.pingRate(), wanted);
    if (renderer_) renderer_->setDemand(sonar, d);
}

v1::Envelope Server::serverInfo() const {
    v1::Envelope e;
    auto& info = *e.mutable_server_info();
    info.set_protocol_major(v1::PROTOCOL_MAJOR);
    info.set_protocol_minor(protocol::kProtocolMinor);
    info.set_server_version(SONARSIM_VERSION);
    for (const char* c : {"lockstep", "stream.realtime", "stream.fast", "config.set", "pose.mount", "dtype.f32",
                          "dtype.u16", "dtype.u8", "dtype.f32_db"})
        info.add_capabilities(c);
    // Each kind beyond protocol 1.0's FLS.
    for (const sonar::SonarKind* kind : sonar::sonarKinds())
        if (kind != &sonar::defaultSonarKind()) info.add_capabilities("sonar." + kind->type());
    info.add_capabilities("frame.first_returns");
    if (!config_.token.empty()) info.add_capabilities("auth.token");
    for (const auto& s : sonars_) *info.add_sonars() = native::toMessage(s.spec);
    info.set_scene(config_.scene.string());
    info.set_gl_renderer(glRenderer_);
    return e;
}

v1::Envelope Server::stats() const {
    v1::Envelope e;
    auto& st = *e.mutable_stats();
    st.set_uptime(std::chrono::duration<double>(Clock::now() - started_).count());
    for (const auto& s : sonars_) {
        auto& m = *st.add_sonars();
        m.set_sonar(s.spec.name);
        m.set_pings(s.pings);
        *m.mutable_last() = s.last;
        *m.mutable_mean() = s.pings ? scaled(s.sum, 1.0 / double(s.pings)) : v1::StageTimes{};
        m.set_ping_rate(s.spec.pingRate());
    }
    for (const auto& [id, session] : sessions_) {
        auto& c = *st.add_clients();
        c.set_id(id);
        c.set_peer(session->peer());
        c.set_frames_sent(session->counters().framesSent);
        c.set_frames_dropped(session->counters().framesDropped);
        c.set_bytes_sent(session->counters().bytesSent);
        c.set_errors(session->counters().errors);
    }
    st.set_frames_dropped(framesDropped_);
    st.set_connections(accepted_);
    return e;
}

bool Server::checkToken(Session& session, std::uint64_t rid, const std::string& token) {
    const auto now = Clock::now();
    if (session.isLine() && now < session.nextGuess) {
        const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(session.nextGuess - now).count();
        session.sendError(rid, v1::ERROR_CODE_UNAUTHORIZED,
                          "a wrong token came on this line: it takes the next in " + std::to_string(ms) + " ms");
        return false;
    }
    if (tokenMatches(config_.token, token)) {
        session.wrongTokens = 0;
        session.authorized = true;
        return true;
    }
    if (!session.isLine()) {
        // One guess a connection.
        session.sendError(rid, v1::ERROR_CODE_UNAUTHORIZED, "Hello.token does not match this server's token");
        session.closeAfterFlush();
        return false;
    }
    const auto pause = wrongTokenPause(++session.wrongTokens);
    session.nextGuess = now + pause;
    session.sendError(rid, v1::ERROR_CODE_UNAUTHORIZED,
                      "Hello.token does not match this server's token; this line takes the next in " +
                          std::to_string(pause.count()) + " ms");
    return false;
}

void Server::handle(Session& session, const v1::Envelope& m) {
    const std::uint64_t rid = m.request_id();
    auto reply = [&](v1::Envelope e) {
        e.set_request_id(rid);
        session.send(e);
    };
    const char* control = config_.token.empty() || session.authorized ? nullptr : controlName(m);
    if (control)
        return session.sendError(rid, v1::ERROR_CODE_UNAUTHORIZED,
                                 std::string(control) + " needs this server's token: send it in Hello.token");
    try {
        switch (m.body_case()) {
            case v1::Envelope::kHello:
                if (m.hello().protocol_major() != v1::PROTOCOL_MAJOR) {
                    session.sendError(rid, v1::ERROR_CODE_UNSUPPORTED_VERSION,
                                      "protocol " + std::to_string(m.hello().protocol_major()) +
                                          ".x is not served; this server speaks " + std::to_string(v1::PROTOCOL_MAJOR) +
                                          "." + std::to_string(protocol::kProtocolMinor));
                    session.closeAfterFlush();
                    return;
                }
                // A Hello starts a session afresh: on a line it may be another client's.
                session.authorized = false;
                if (!config_.token.empty() && !m.hello().token().empty() &&
                    !checkToken(session, rid, m.hello().token()))
                    return;
                return reply(serverInfo());
            case v1::Envelope::kGetConfig: {
                const auto i = sonarNamed(session, rid, m.get_config().sonar());
                if (!i) return;
                v1::Envelope e;
                *e.mutable_sonar_config() = native::toMessage(sonars_[*i].spec);
                return reply(e);
            }
            case v1::Envelope::kSetConfig: {
                const auto i = sonarNamed(session, rid, m.set_config().config().name());
                if (!i) return;
                const bool restart = native::restartsScan(sonars_[*i].spec, m.set_config().config());
                sonars_[*i].spec = native::applyConfig(sonars_[*i].spec, m.set_config().config());
                ++sonars_[*i].configsQueued;
                ++session.configsInFlight;
                updateDemand(*i);
                renderer_->configure(session.id(), rid, *i, sonars_[*i].spec, restart);
                return;  // answered once the render thread has it
            }
            case v1::Envelope::kPose: {
                const auto& p = m.pose();
                if (!std::isfinite(p.stamp()))
                    return session.sendError(rid, v1::ERROR_CODE_INVALID_POSE, "stamp: must be finite");
                std::optional<std::size_t> mounted;
                Pose mount;
                if (p.has_mount()) {
                    mounted = sonarNamed(session, rid, p.sonar());
                    if (!mounted) return;
                    mount = native::fromMessage(p.mount(), "mount");
                }
                if (p.has_vehicle()) renderer_->setVehicle(native::fromMessage(p.vehicle(), "vehicle"), p.stamp());
                if (mounted) {
                    sonars_[*mounted].spec.mount = mount;
                    ++sonars_[*mounted].configsQueued;
                    renderer_->configure(0, 0, *mounted, sonars_[*mounted].spec);
                }
                return;
            }
            case v1::Envelope::kPingRequest: {
                const auto& r = m.ping_request();
                const auto i = sonarNamed(session, rid, r.sonar());
                if (!i) return;
                if (!std::isfinite(r.stamp()))
                    return session.sendError(rid, v1::ERROR_CODE_INVALID_POSE, "stamp: must be finite");
                std::optional<Pose> vehicle;
                if (r.has_vehicle()) vehicle = native::fromMessage(r.vehicle(), "vehicle");
                if (session.pingsInFlight >= kMaxPingsInFlight)
                    return session.sendError(
                        rid, v1::ERROR_CODE_BUSY,
                        std::to_string(kMaxPingsInFlight) + " pings already queued for this client; wait for a frame");
                ++session.pingsInFlight;
                renderer_->requestPing(session.id(), rid, *i, vehicle, r.stamp());
                return;
            }
            case v1::Envelope::kSubscribe: {
                const auto& s = m.subscribe();
                const auto i = sonarNamed(session, rid, s.sonar());
                if (!i) return;
                if (s.mode() != v1::STREAM_MODE_REALTIME && s.mode() != v1::STREAM_MODE_FAST)
                    return session.sendError(
                        rid, v1::ERROR_CODE_INVALID_CONFIG,
                        "mode: " + std::to_string(int(s.mode())) + " is not REALTIME (1) or FAST (2)");
                if (!(s.rate() == 0.0 || (s.rate() >= kMinRate && std::isfinite(s.rate()))))
                    return session.sendError(rid, v1::ERROR_CODE_INVALID_CONFIG,
                                             "rate: must be 0 (no cap) or a finite rate of at least 0.001 Hz");
                session.subscriptions[*i] = Subscription{s.mode(), s.rate(), {}};
                updateDemand(*i);
                return;
            }
            case v1::Envelope::kUnsubscribe: {
                const auto i = sonarNamed(session, rid, m.unsubscribe().sonar());
                if (!i) return;
                session.subscriptions.erase(*i);
                updateDemand(*i);
                return;
            }
            case v1::Envelope::kGetStats:
                return reply(stats());
            default:
                return session.sendError(rid, v1::ERROR_CODE_NOT_SUPPORTED,
                                         std::string(bodyName(m.body_case())) + " is sent by servers, not to them");
        }
    } catch (const native::InvalidMessage& e) {
        session.sendError(rid, e.code(), e.what());
    }
}

void Server::deliver(Delivery d) {
    if (d.kind == Delivery::Kind::HeadFrame || d.kind == Delivery::Kind::HeadFailed) {
        const auto head = heads_.find(d.session);
        if (head == heads_.end()) return;
        if (d.kind == Delivery::Kind::HeadFrame)
            head->second.session->onFrame(*d.raw, d.requestId);
        else
            head->second.session->onRenderFailed(d.error, d.requestId);
        return;
    }
    auto& sonar = sonars_.at(d.sonar);
    if (d.frame) {
        ++sonar.pings;
        v1::StageTimes t;
        t.set_render_ms(d.timings.renderMs);
        t.set_readback_ms(d.timings.readbackMs);
        t.set_binning_ms(d.timings.binningMs);
        t.set_encode_ms(d.encodeMs);
        t.set_total_ms(d.timings.totalMs + d.encodeMs);
        sonar.last = t;
        addTimes(sonar.sum, t);
    }
    if (d.kind == Delivery::Kind::StreamFrame) return streamFrame(d);
    if (d.kind == Delivery::Kind::StreamFailed) {
        std::cerr << "sonarsimd: " << sonar.spec.name << ": " << d.error << "\n";
        return;
    }
    const bool configured = d.kind == Delivery::Kind::ConfigApplied || d.kind == Delivery::Kind::ConfigFailed;
    // Once every queued change is in, the render thread's config is the truth
    // (it differs from ours only if a change failed).
    if (configured && --sonar.configsQueued == 0) {
        sonar.spec = d.spec;
        updateDemand(d.sonar);
    }
    const auto it = sessions_.find(d.session);
    if (it == sessions_.end()) return;  // the requester has gone, or nobody asked
    Session& session = *it->second;
    switch (d.kind) {
        case Delivery::Kind::LockstepFrame:
            --session.pingsInFlight;
            session.sendFrame(d.frame, false);
            break;
        case Delivery::Kind::ConfigApplied: {
            --session.configsInFlight;
            v1::Envelope e;
            e.set_request_id(d.requestId);
            *e.mutable_sonar_config() = native::toMessage(d.spec);
            session.send(e);
            break;
        }
        case Delivery::Kind::PingFailed:
            --session.pingsInFlight;
            session.sendError(d.requestId, v1::ERROR_CODE_RENDER_FAILED, d.error);
            break;
        case Delivery::Kind::ConfigFailed:
            --session.configsInFlight;
            session.sendError(d.requestId, v1::ERROR_CODE_RENDER_FAILED, d.error);
            break;
        case Delivery::Kind::StreamFrame:
        case Delivery::Kind::StreamFailed:
        case Delivery::Kind::HeadFrame:
        case Delivery::Kind::HeadFailed:
            break;
    }
}

void Server::streamFrame(const Delivery& d) {
    const auto now = Clock::now();
    const double pingRate = sonars_[d.sonar].spec.pingRate();
    for (auto& [id, session] : sessions_) {
        const auto it = session->subscriptions.find(d.sonar);
        if (it == session->subscriptions.end()) continue;
        Subscription& sub = it->second;
        // Each client gets at most its rate: realtime ones also at most the
        // ping rate (a fast subscriber may drive the sonar faster).
        double rate = sub.rate > 0 ? sub.rate : std::numeric_limits<double>::infinity();
        if (sub.mode == v1::STREAM_MODE_REALTIME) rate = std::min(rate, pingRate);
        if (std::isfinite(rate)) {
            const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate));
            if (now + period / 4 < sub.next) continue;
            sub.next = std::max(sub.next + period, now + period * 3 / 4);
        }
        session->sendFrame(d.frame, true);
    }
}

}  // namespace sonarsim::daemon
