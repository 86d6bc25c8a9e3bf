#include "daemon/render_thread.hpp"

#include <chrono>

#include "native/native_codec.hpp"
#include "sonar/msis/scan_schedule.hpp"
#include "sonarsim_protocol/framing.hpp"

namespace sonarsim::daemon {

using Clock = std::chrono::steady_clock;

RenderThread::RenderThread(const RunConfig& config, const scene::Scene& scene, Sink sink)
    : config_(config), scene_(scene), sink_(std::move(sink)), vehicle_(config.vehiclePose) {
    for (const auto& spec : config.sonars) sonars_.push_back(Sonar{spec, nullptr, {}, {}, {}});
    for (const auto& head : config.heads) heads_.push_back(Head{head.name, head.mount, nullptr, {}});
    std::promise<void> ready;
    auto started = ready.get_future();
    thread_ = std::thread([this, &ready] { run(ready); });
    try {
        started.get();
    } catch (...) {
        thread_.join();
        throw;
    }
}

RenderThread::~RenderThread() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void RenderThread::setVehicle(const Pose& vehicle, double stamp) {
    std::lock_guard<std::mutex> lock(mutex_);
    vehicle_ = vehicle;
    stamp_ = stamp;
}

void RenderThread::setDemand(std::size_t sonar, Demand demand) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        sonars_.at(sonar).demand = demand;
    }
    wake_.notify_all();
}

void RenderThread::requestPing(std::uint64_t session, std::uint64_t requestId, std::size_t sonar,
                               std::optional<Pose> vehicle, double stamp) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        // The pose is the one in force when the request arrived, not when it renders.
        jobs_.push_back(Job{Job::Kind::Ping, session, requestId, sonar, vehicle.value_or(vehicle_), stamp, {}});
    }
    wake_.notify_all();
}

void RenderThread::configure(std::uint64_t session, std::uint64_t requestId, std::size_t sonar, const SonarSpec& spec,
                             bool restartScan) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        jobs_.push_back(
            Job{Job::Kind::Configure, session, requestId, sonar, std::nullopt, 0.0, spec, 0.0, restartScan});
    }
    wake_.notify_all();
}

void RenderThread::requestHeadPing(std::uint64_t session, std::uint64_t order, std::size_t head,
                                   const sonar::FlsConfig& beam, double azimuth) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        jobs_.push_back(Job{Job::Kind::HeadPing, session, order, head, vehicle_, stamp_,
                            SonarSpec{heads_.at(head).name, {}, beam}, azimuth});
    }
    wake_.notify_all();
}

sonar::RenderResources RenderThread::resources() const { return {*context_, scene_, config_.shaderDir}; }

void RenderThread::deliver(Lane& lane, Delivery d) {
    lane.stage->post([this, d = std::move(d)]() mutable { sink_(std::move(d)); });
}

void RenderThread::finishOn(Lane& lane, Delivery d, std::function<void(Delivery&)> finish) {
    lane.binning = lane.stage->post([this, d = std::move(d), finish = std::move(finish)]() mutable {
        try {
            finish(d);
        } catch (const std::exception& e) {
            fail(d, e.what());
        }
        sink_(std::move(d));
    });
}

void RenderThread::fail(Delivery& d, const std::string& why) {
    d.error = "rendering failed: " + why;
    d.frame.reset();
    d.raw.reset();
    if (d.kind == Delivery::Kind::HeadFrame) {
        d.kind = Delivery::Kind::HeadFailed;
    } else if (d.kind == Delivery::Kind::LockstepFrame) {
        d.kind = Delivery::Kind::PingFailed;
    } else {
        // Reported through the sink (the server logs it); a sonar that
        // keeps failing is retried once a second, not in a tight loop.
        d.kind = Delivery::Kind::StreamFailed;
        std::lock_guard<std::mutex> lock(mutex_);
        sonars_[d.sonar].lastPing = Clock::now() + std::chrono::seconds(1);
    }
}

void RenderThread::renderHead(const Job& job) {
    Head& h = heads_[job.sonar];
    Delivery d;
    d.kind = Delivery::Kind::HeadFrame;
    d.sonar = job.sonar;
    d.session = job.session;
    d.requestId = job.requestId;
    // The last ping's binning reads the model that this one may rebuild or retune.
    h.lane.stage->waitFor(h.lane.binning);
    try {
        if (h.beam)
            h.beam->configure(job.spec, false);
        else
            h.beam = std::make_unique<sonar::FlsModel>(job.spec, resources(), false);
        const Pose head = sonar::headPose(*job.vehicle * h.mount, job.azimuth);
        sonar::SonarModel::Finish finish = h.beam->render(head, job.stamp);
        finishOn(h.lane, std::move(d), [finish = std::move(finish), number = h.lane.pings++](Delivery& out) {
            sonar::SonarFrame frame = finish(out.timings);
            frame.pingNumber = number;
            out.raw = std::make_shared<const sonar::SonarFrame>(std::move(frame));
        });
    } catch (const std::exception& e) {
        fail(d, e.what());
        deliver(h.lane, std::move(d));
    }
}

void RenderThread::render(std::size_t index, const Pose& vehicle, double stamp, Delivery d) {
    Sonar& s = sonars_[index];
    d.sonar = index;
    s.lane.stage->waitFor(s.lane.binning);
    try {
        if (!s.model) throw std::runtime_error("sonar '" + s.spec.name + "' has no model");
        // What the stage finishes: the model's binning, then the native frame.
        // The count is the sonar's, across reconfigurations that rebuild its model.
        sonar::SonarModel::Finish finish = s.model->render(vehicle * s.spec.mount, stamp);
        finishOn(s.lane, std::move(d),
                 [finish = std::move(finish), spec = s.spec, number = s.lane.pings++](Delivery& out) {
                     sonar::SonarFrame frame = finish(out.timings);
                     frame.pingNumber = number;
                     const auto t0 = Clock::now();
                     protocol::v1::Envelope envelope;
                     envelope.set_request_id(out.requestId);
                     *envelope.mutable_sonar_frame() = native::toMessage(frame, spec);
                     out.frame = std::make_shared<const std::string>(protocol::encodeFrame(envelope));
                     out.encodeMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
                 });
    } catch (const std::exception& e) {
        fail(d, e.what());
        deliver(s.lane, std::move(d));
    }
}

void RenderThread::apply(const Job& job) {
    Sonar& s = sonars_[job.sonar];
    Delivery d;
    d.sonar = job.sonar;
    d.session = job.session;
    d.requestId = job.requestId;
    d.kind = Delivery::Kind::ConfigApplied;
    // The last ping's binning reads the model that this may rebuild or retune.
    s.lane.stage->waitFor(s.lane.binning);
    try {
        if (s.model)
            s.model->configure(job.spec, job.restartScan);
        else
            s.model = sonar::makeSonarModel(job.spec, resources());
        s.spec = job.spec;
    } catch (const std::exception& e) {
        d.kind = Delivery::Kind::ConfigFailed;
        d.error = std::string("cannot apply the config of '") + s.spec.name + "': " + e.what() +
                  (s.model ? "; the previous config stays" : "");
    }
    d.spec = s.spec;
    deliver(s.lane, std::move(d));
}

void RenderThread::run(std::promise<void>& ready) {
    try {
        context_ = gl::createContext(config_.backend);
        contextInfo_ = context_->info();
        for (auto& s : sonars_) s.model = sonar::makeSonarModel(s.spec, resources());
    } catch (...) {
        sonars_.clear();
        heads_.clear();
        context_.reset();
        ready.set_exception(std::current_exception());
        return;
    }
    ready.set_value();

    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
        if (!jobs_.empty()) {
            const Job job = std::move(jobs_.front());
            jobs_.pop_front();
            lock.unlock();
            if (job.kind == Job::Kind::Configure) {
                apply(job);
            } else if (job.kind == Job::Kind::HeadPing) {
                renderHead(job);
            } else {
                Delivery d;
                d.kind = Delivery::Kind::LockstepFrame;
                d.session = job.session;
                d.requestId = job.requestId;
                render(job.sonar, *job.vehicle, job.stamp, std::move(d));
            }
            lock.lock();
            continue;
        }
        // The streaming sonar that is due first; fast ones are always due,
        // the one that pinged longest ago first.
        const auto now = Clock::now();
        std::optional<std::size_t> next;
        Clock::time_point due = Clock::time_point::max();
        for (std::size_t i = 0; i < sonars_.size(); ++i) {
            const auto& s = sonars_[i];
            if (!s.demand.fast && s.demand.rate <= 0.0) continue;
            const auto at = s.demand.fast ? s.lastPing
                                          : s.lastPing + std::chrono::duration_cast<Clock::duration>(
                                                             std::chrono::duration<double>(1.0 / s.demand.rate));
            if (at < due) {
                due = at;
                next = i;
            }
        }
        if (!next) {
            wake_.wait(lock);
            continue;
        }
        if (due > now) {
            wake_.wait_until(lock, due);
            continue;
        }
        Sonar& s = sonars_[*next];
        // A clock that fell behind restarts from now rather than bursting.
        const auto period =
            s.demand.fast
                ? Clock::duration::zero()
                : std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / s.demand.rate));
        s.lastPing = (now - due > period) ? now : due;
        if (s.demand.fast) s.lastPing = now;
        const Pose vehicle = vehicle_;
        const double stamp = stamp_;
        lock.unlock();
        Delivery d;
        d.kind = Delivery::Kind::StreamFrame;
        render(*next, vehicle, stamp, std::move(d));
        lock.lock();
    }
    // GL objects go before the context, once nothing bins with them.
    lock.unlock();
    for (auto& s : sonars_) s.lane.stage->drain();
    for (auto& h : heads_) h.lane.stage->drain();
    for (auto& s : sonars_) s.model.reset();
    for (auto& h : heads_) h.beam.reset();
    context_.reset();
}

}  // namespace sonarsim::daemon
