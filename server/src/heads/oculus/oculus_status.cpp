#include "heads/oculus/oculus_status.hpp"

#include <stdexcept>

#include "heads/ipv4.hpp"
#include "heads/oculus/oculus_messages.hpp"

namespace sonarsim::heads::oculus {

namespace {

constexpr std::uint16_t kDeviceTypeImagingSonar = 1;  // OculusDeviceType
constexpr std::uint32_t kMainRun = 3;                 // OculusMasterStatusType

}  // namespace

std::string statusDatagram(Model model, const std::string& ipv4, const std::string& connected) {
    StatusMessage s;
    s.head.srcDeviceId = kDeviceId;
    s.head.dstDeviceId = 0xFFFF;
    s.deviceId = kDeviceId;
    s.deviceType = kDeviceTypeImagingSonar;
    s.partNumber = partNumber(model);
    s.status = kMainRun;
    const auto address = parseIpv4(ipv4);
    if (!address) throw std::invalid_argument("oculus status: '" + ipv4 + "' is not a dotted IPv4 address");
    s.ipAddr = *address;
    s.ipMask = {255, 255, 255, 0};
    if (!connected.empty()) {
        const auto peer = parseIpv4(connected);
        if (!peer) throw std::invalid_argument("oculus status: '" + connected + "' is not a dotted IPv4 address");
        s.connectedIpAddr = *peer;
    }
    return s.encode();
}

}  // namespace sonarsim::heads::oculus
