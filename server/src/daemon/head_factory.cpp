#include "daemon/head_factory.hpp"

#include "heads/ipv4.hpp"
#include "heads/nmea0183/depth_sounder_head.hpp"
#include "heads/oculus/oculus_head.hpp"
#include "heads/oculus/oculus_status.hpp"
#include "heads/ping1d/ping1d_head.hpp"
#include "heads/ping360/ping360_head.hpp"
#include "io/endpoint.hpp"
#include "sonar/msis/msis_config.hpp"
#include "sonar/presets.hpp"

namespace sonarsim::daemon {

std::unique_ptr<heads::DeviceHead> makeHead(const HeadSpec& spec) {
    switch (spec.kind) {
        case HeadKind::Ping360:
            return std::make_unique<heads::ping360::Ping360Head>(sonar::beamConfig(sonar::ping360Config()), spec.dbMin,
                                                                 spec.dbMax);
        case HeadKind::Ping1D:
            return std::make_unique<heads::ping1d::Ping1DHead>(sonar::echoSounderBeam(), spec.dbMin, spec.dbMax);
        case HeadKind::Oculus:
            return std::make_unique<heads::oculus::OculusHead>(heads::oculus::parseModel(spec.model));
        case HeadKind::Nmea0183: {
            heads::nmea0183::DepthSounderSettings s;
            s.talker = spec.talker;
            s.offset = spec.offset;
            s.rate = spec.rate;
            s.maxRange = spec.maxRange;
            return std::make_unique<heads::nmea0183::DepthSounderHead>(sonar::echoSounderBeam(), s);
        }
    }
    throw std::invalid_argument(std::string("no head of type ") + headTypeName(spec.kind) + " is built in");
}

std::string headDescription(const HeadSpec& spec) {
    if (spec.kind == HeadKind::Oculus)
        return std::string("Oculus ") + heads::oculus::modelName(heads::oculus::parseModel(spec.model));
    return headLabel(spec.kind);
}

std::string oculusStatus(const HeadSpec& spec, const std::string& connected) {
    // The address a client is to connect to: the head's TCP host, or the
    // loopback for a wildcard bind (a real head reports its own address).
    std::string host = io::parseEndpoint(spec.listen.at(0)).host;
    if (host == "0.0.0.0" || host.find(':') != std::string::npos) host = "127.0.0.1";
    std::string client = connected.empty() ? "" : io::parseEndpoint(connected).host;
    if (!heads::parseIpv4(client)) client.clear();
    return heads::oculus::statusDatagram(heads::oculus::parseModel(spec.model), host, client);
}

HeadTiming headTiming(const HeadSpec& spec, bool paced) {
    HeadTiming timing;
    if (!spec.realisticTiming) return timing;
    if (spec.kind == HeadKind::Ping360) {
        const sonar::MsisConfig ping360 = sonar::ping360Config();  // its motor: motor_step_time a step
        timing.turnTime = ping360.motorStepTime / ping360.step;
    }
    timing.echo = true;
    timing.lineRate = paced ? spec.baud / 10.0 : 0.0;
    return timing;
}

}  // namespace sonarsim::daemon
