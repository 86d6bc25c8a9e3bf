#include "daemon/render_thread.hpp"

#include <chrono>

#include "heads/native/native_codec.hpp"
#include "sonarsim_protocol/framing.hpp"

namespace sonarsim::daemon {

using Clock = std::chrono::steady_clock;

RenderThread::RenderThread(const RunConfig& config, const scene::Scene& scene, Sink sink)
    : config_(config), scene_(scene), sink_(std::move(sink)), vehicle_(config.vehiclePose) {
    for (const auto& spec : config.sonars) {
        sonars_.push_back(Sonar{spec, nullptr, 0, {}, {}, std::nullopt});
        if (spec.msis) sonars_.back().scan.emplace(*spec.msis);
    }
    for (const auto& head : config.heads)
        heads_.push_back(
            Sonar{SonarSpec{head.name, head.mount, {}, std::nullopt, std::nullopt}, nullptr, 0, {}, {}, std::nullopt});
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
                            SonarSpec{heads_.at(head).spec.name, {}, beam, std::nullopt, std::nullopt}, azimuth});
    }
    wake_.notify_all();
}

void RenderThread::deliver(Sonar& s, Delivery d) {
    s.stage->post([this, d = std::move(d)]() mutable { sink_(std::move(d)); });
}

void RenderThread::finishOn(Sonar& s, Delivery d, std::function<void(Delivery&)> finish) {
    s.binning = s.stage->post([this, d = std::move(d), finish = std::move(finish)]() mutable {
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
    Sonar& h = heads_[job.sonar];
    Delivery d;
    d.kind = Delivery::Kind::HeadFrame;
    d.sonar = job.sonar;
    d.session = job.session;
    d.requestId = job.requestId;
    // The last ping's binning reads the pipeline that this one may rebuild or retune.
    h.stage->waitFor(h.binning);
    try {
        if (!h.pipeline || !sonar::sameGeometry(job.spec.fls, h.spec.fls))
            h.pipeline = std::make_unique<FlsPipeline>(*context_, scene_, config_.shaderDir, job.spec.fls);
        else
            h.pipeline->retune(job.spec.fls);
        h.spec.fls = job.spec.fls;
        const Pose head = sonar::headPose(*job.vehicle * h.spec.mount, job.azimuth);
        const FlsPipeline::Rendered rendered = h.pipeline->render(head, job.stamp);
        finishOn(h, std::move(d), [rendered, number = h.pings++, pipeline = h.pipeline.get()](Delivery& out) {
            sonar::SonarFrame frame = pipeline->bin(rendered, &out.timings);
            frame.pingNumber = number;
            out.raw = std::make_shared<const sonar::SonarFrame>(std::move(frame));
        });
    } catch (const std::exception& e) {
        fail(d, e.what());
        deliver(h, std::move(d));
    }
}

void RenderThread::render(std::size_t index, const Pose& vehicle, double stamp, Delivery d) {
    Sonar& s = sonars_[index];
    d.sonar = index;
    s.stage->waitFor(s.binning);
    try {
        if (!s.pipeline) throw std::runtime_error("sonar '" + s.spec.name + "' has no pipeline");
        const Pose sonarPose = vehicle * s.spec.mount;
        // What the stage finishes: binning (unless done here), then the native frame.
        std::function<sonar::SonarFrame(StageTimings&)> finish;
        if (s.scan) {
            // An MSIS pings where its head points now, at the vehicle pose of this
            // ping; the frame gives the head angle on the mount, as the FLS its beams.
            const sonar::ScanPing head = s.scan->next();
            const FlsPipeline::Rendered rendered = s.pipeline->render(sonar::headPose(sonarPose, head.azimuth), stamp);
            finish = [rendered, sonarPose, azimuth = head.azimuth, pipeline = s.pipeline.get()](StageTimings& t) {
                sonar::SonarFrame frame = pipeline->bin(rendered, &t);
                frame.sonarPose = sonarPose;
                for (auto& a : frame.beamAzimuths) a += float(azimuth);
                return frame;
            };
        } else if (s.spec.sss) {
            // An SSS renders its two channels at the vehicle pose of this ping,
            // one after the other on its one pipeline, so both are binned here;
            // their stage times add up.
            StageTimings both;
            const auto channel = [&](const Pose& pose) {
                StageTimings t;
                sonar::SonarFrame line = s.pipeline->ping(pose, stamp, &t);
                both += t;
                return line;
            };
            auto frame = std::make_shared<sonar::SonarFrame>(sonar::sideScanPing(*s.spec.sss, sonarPose, channel));
            finish = [frame, both](StageTimings& t) {
                t = both;
                return std::move(*frame);
            };
        } else {
            const FlsPipeline::Rendered rendered = s.pipeline->render(sonarPose, stamp);
            finish = [rendered, pipeline = s.pipeline.get()](StageTimings& t) { return pipeline->bin(rendered, &t); };
        }
        // The count is the sonar's, across reconfigurations that rebuild its pipeline.
        finishOn(s, std::move(d), [finish, spec = s.spec, number = s.pings++](Delivery& out) {
            sonar::SonarFrame frame = finish(out.timings);
            frame.pingNumber = number;
            const auto t0 = Clock::now();
            protocol::v1::Envelope envelope;
            envelope.set_request_id(out.requestId);
            *envelope.mutable_sonar_frame() = heads::native::toMessage(frame, spec);
            out.frame = std::make_shared<const std::string>(protocol::encodeFrame(envelope));
            out.encodeMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        });
    } catch (const std::exception& e) {
        fail(d, e.what());
        deliver(s, std::move(d));
    }
}

void RenderThread::apply(const Job& job) {
    Sonar& s = sonars_[job.sonar];
    Delivery d;
    d.sonar = job.sonar;
    d.session = job.session;
    d.requestId = job.requestId;
    d.kind = Delivery::Kind::ConfigApplied;
    // The last ping's binning reads the pipeline that this may rebuild or retune.
    s.stage->waitFor(s.binning);
    try {
        if (!s.pipeline || !sonar::sameGeometry(job.spec.fls, s.spec.fls)) {
            // The old pipeline stays until the new one exists.
            auto pipeline = std::make_unique<FlsPipeline>(*context_, scene_, config_.shaderDir, job.spec.fls);
            s.pipeline = std::move(pipeline);
        } else {
            s.pipeline->retune(job.spec.fls);
        }
        // Only the head's angles come from the schedule (the ping rate is
        // SonarSpec::pingRate of the spec in force), so other changes keep the head where it is.
        if (job.spec.msis && (job.restartScan || !s.scan)) s.scan.emplace(*job.spec.msis);
        s.spec = job.spec;
    } catch (const std::exception& e) {
        d.kind = Delivery::Kind::ConfigFailed;
        d.error = std::string("cannot apply the config of '") + s.spec.name + "': " + e.what() +
                  (s.pipeline ? "; the previous config stays" : "");
    }
    d.spec = s.spec;
    deliver(s, std::move(d));
}

void RenderThread::run(std::promise<void>& ready) {
    try {
        context_ = gl::createContext(config_.backend);
        contextInfo_ = context_->info();
        for (auto& s : sonars_)
            s.pipeline = std::make_unique<FlsPipeline>(*context_, scene_, config_.shaderDir, s.spec.fls);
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
    for (auto& s : sonars_) s.stage->drain();
    for (auto& h : heads_) h.stage->drain();
    for (auto& s : sonars_) s.pipeline.reset();
    for (auto& h : heads_) h.pipeline.reset();
    context_.reset();
}

}  // namespace sonarsim::daemon
