// The status datagram an Oculus broadcasts about once a second on UDP
// 52102, by which clients find it (docs/wire-formats.md §2.1, §2.5).
#pragma once

#include <string>

#include "heads/oculus/oculus_model.hpp"

namespace sonarsim::heads::oculus {

// The 142-byte OculusStatusMsg of a `model` at `ipv4` (dotted, e.g.
// "127.0.0.1"): deviceId kDeviceId, deviceType 1 (imaging sonar), the
// model's partNumber, status 3 (MainRun: master status bits 0-2, no pause,
// temperature or transmit flags), ipAddr in network byte order, ipMask
// 255.255.255.0, connectedIpAddr the host connected to it (`connected`;
// 0.0.0.0 when empty, as a head no one is connected to reports); versions,
// MAC, temperatures and pressure 0 (not simulated). Its header: oculusId
// 0x4F53, srcDeviceId kDeviceId, dstDeviceId 0xFFFF (everyone), msgId 0
// (Oculus.h names no status id), payloadSize 126. Throws
// std::invalid_argument for an address that is not four dot-separated
// decimal numbers 0-255.
std::string statusDatagram(Model model, const std::string& ipv4, const std::string& connected = "");

}  // namespace sonarsim::heads::oculus
