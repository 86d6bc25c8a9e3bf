// The one thread that owns the GL context: it renders every sonar, in
// lockstep when asked and on each sonar's ping clock while anyone streams.
// Each rendered ping is binned on its sonar's own second stage, while this
// thread renders the next sonar's; a sonar's next ping waits for its last
// to be binned, and no sonar waits for another's binning. Other threads
// talk to it only through the calls below, which never wait for a render.
// What it hands out leaves through the sink, from the stage threads: each
// sonar's (and each head's) in the order it was asked for.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "daemon/run_config.hpp"
#include "gl/headless_context.hpp"
#include "parallel/ordered_stage.hpp"
#include "scene/sdf_world.hpp"
#include "sonar/fls/fls_model.hpp"
#include "sonar/sonar_model.hpp"

namespace sonarsim::daemon {

// What the render thread hands out, frame or reply. The frame bytes are the
// whole native frame (TCP framing) of an Envelope, shared by every receiver.
struct Delivery {
    enum class Kind {
        StreamFrame,
        LockstepFrame,
        ConfigApplied,
        StreamFailed,
        PingFailed,
        ConfigFailed,
        HeadFrame,
        HeadFailed
    };
    Kind kind = Kind::StreamFrame;
    std::size_t sonar = 0;
    std::uint64_t session = 0;  // the requester; 0 for stream frames
    std::uint64_t requestId = 0;
    std::shared_ptr<const std::string> frame;      // Stream/LockstepFrame
    std::shared_ptr<const sonar::SonarFrame> raw;  // HeadFrame: a device head encodes it itself
    SonarSpec spec;                                // ConfigApplied: the config now in force
    std::string error;                             // *Failed
    sonar::StageTimings timings;
    double encodeMs = 0.0;
};

// How often each sonar must ping for its subscribers.
struct Demand {
    bool fast = false;  // as fast as possible
    double rate = 0.0;  // Hz, realtime; 0 = nobody streams
};

class RenderThread {
public:
    using Sink = std::function<void(Delivery)>;

    // Starts the thread, which creates the GL context and the pipelines;
    // returns once they exist. Throws what creating them threw.
    RenderThread(const RunConfig& config, const scene::Scene& scene, Sink sink);
    ~RenderThread();

    const gl::ContextInfo& contextInfo() const { return contextInfo_; }

    void setVehicle(const Pose& vehicle, double stamp);
    void setDemand(std::size_t sonar, Demand demand);
    // Lockstep: render now, in order; `vehicle` unset means the last pose.
    void requestPing(std::uint64_t session, std::uint64_t requestId, std::size_t sonar, std::optional<Pose> vehicle,
                     double stamp);
    // Takes effect after the requests queued before it. An MSIS keeps its
    // head where it is unless `restartScan`: then its next ping is at sector_start.
    void configure(std::uint64_t session, std::uint64_t requestId, std::size_t sonar, const SonarSpec& spec,
                   bool restartScan = false);
    // A device head's ping (heads[head] of the config): one beam as `beam`
    // says, the head turned to `azimuth` (rad, + starboard) on its mount, at
    // the vehicle's pose now. Delivered as a HeadFrame to `session`, with `order` as its requestId.
    void requestHeadPing(std::uint64_t session, std::uint64_t order, std::size_t head, const sonar::FlsConfig& beam,
                         double azimuth);

private:
    struct Job {
        enum class Kind { Ping, Configure, HeadPing } kind;
        std::uint64_t session, requestId;
        std::size_t sonar;  // or the head, for HeadPing
        std::optional<Pose> vehicle;
        double stamp;
        SonarSpec spec;            // Configure; HeadPing: its fls is the beam
        double azimuth = 0.0;      // HeadPing: rad, + starboard
        bool restartScan = false;  // Configure
    };
    // Bins, encodes and delivers one sonar's (or head's) pings, in order.
    struct Lane {
        std::unique_ptr<parallel::OrderedStage> stage = std::make_unique<parallel::OrderedStage>();  // a thread
        std::uint64_t binning = 0;  // the stage's ticket for its last ping
        std::uint64_t pings = 0;    // the ping count, across rebuilds of the model
    };
    struct Sonar {
        SonarSpec spec;
        std::unique_ptr<sonar::SonarModel> model;
        Demand demand;
        std::chrono::steady_clock::time_point lastPing{};
        Lane lane;
    };
    struct Head {
        std::string name;
        Pose mount;
        std::unique_ptr<sonar::FlsModel> beam;  // made at the first ping; each ping gives its own beam
        Lane lane;
    };

    void run(std::promise<void>& ready);
    // Renders one ping of sonars_[sonar] and queues its binning; `d` says
    // who asked (kind LockstepFrame or StreamFrame).
    void render(std::size_t sonar, const Pose& vehicle, double stamp, Delivery d);
    void apply(const Job& job);
    void renderHead(const Job& job);
    // Hands `d` to the sink after everything queued before it on `lane`.
    void deliver(Lane& lane, Delivery d);
    // The same, once `finish` has completed `d` on the lane's stage
    // (binning, encoding); what it throws makes `d` a failure. Its ticket is the lane's last.
    void finishOn(Lane& lane, Delivery d, std::function<void(Delivery&)> finish);
    sonar::RenderResources resources() const;
    // `d` as the failure of what it was to carry.
    void fail(Delivery& d, const std::string& why);

    const RunConfig& config_;
    const scene::Scene& scene_;
    Sink sink_;
    std::unique_ptr<gl::HeadlessContext> context_;
    gl::ContextInfo contextInfo_;

    std::mutex mutex_;  // guards what follows
    std::condition_variable wake_;
    std::deque<Job> jobs_;
    std::vector<Sonar> sonars_;
    std::vector<Head> heads_;
    Pose vehicle_;
    double stamp_ = 0.0;
    bool stop_ = false;

    std::thread thread_;
};

}  // namespace sonarsim::daemon
