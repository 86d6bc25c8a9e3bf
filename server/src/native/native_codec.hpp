// The native head: the internal frame, poses and sonar configs as messages
// of protocol/sonarsim.proto, and back. Pure: no sockets, no GL.
#pragma once

#include <string>

#include "sonar/sonar_frame.hpp"
#include "sonar/sonar_spec.hpp"
#include "sonarsim.pb.h"

namespace sonarsim::native {

namespace v1 = ::sonarsim::v1;

// A message value that cannot be taken; the text names the field.
class InvalidMessage : public std::invalid_argument {
public:
    InvalidMessage(v1::ErrorCode code, const std::string& text) : std::invalid_argument(text), code_(code) {}
    v1::ErrorCode code() const { return code_; }

private:
    v1::ErrorCode code_;
};

v1::Pose3 toMessage(const Pose& pose);
// Throws InvalidMessage(INVALID_POSE) for NaN, infinity or a quaternion
// whose norm is not 1 (within 1e-6); `field` names it.
Pose fromMessage(const v1::Pose3& pose, const std::string& field);

// Every field set.
v1::SonarConfig toMessage(const sonar::SonarSpec& spec);
// `current` with the fields that `update` sets, validated; throws
// InvalidMessage(INVALID_CONFIG) naming the field.
sonar::SonarSpec applyConfig(const sonar::SonarSpec& current, const v1::SonarConfig& update);
// Whether `update` sets a field that restarts a scanning head's scan (an
// MSIS's step, sector_start, sector_stop, scan_mode): its table says which.
bool restartsScan(const sonar::SonarSpec& spec, const v1::SonarConfig& update);

// The frame, with its samples in the config's sample type.
v1::SonarFrame toMessage(const sonar::SonarFrame& frame, const sonar::SonarSpec& spec);

v1::DataType toMessage(sonar::SampleType type);

}  // namespace sonarsim::native
