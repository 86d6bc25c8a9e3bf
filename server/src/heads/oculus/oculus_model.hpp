// What tells an Oculus M750d from an M1200d: its name, its part number and
// the fan of each of its two frequency modes.
#pragma once

#include <cstdint>
#include <string>

#include "sonar/fls_config.hpp"

namespace sonarsim::heads::oculus {

enum class Model { M750d, M1200d };

// The emulated sonar's device id: its status's deviceId and its messages'
// srcDeviceId (a choice; Oculus.h gives none).
constexpr std::uint16_t kDeviceId = 1;

// SimpleFire's masterMode (Oculus.h: 1 low frequency, wide aperture; 2 high frequency, narrow).
constexpr std::uint8_t kLowFrequency = 1;
constexpr std::uint8_t kHighFrequency = 2;

// "m750d" or "m1200d" (the config's `model:`); throws std::invalid_argument naming them otherwise.
Model parseModel(const std::string& name);
// "M750d", "M1200d": the name in log lines.
const char* modelName(Model model);
// OculusPartNumberType (Oculus.h, docs/wire-formats.md §2.5): 1032 and 1042.
std::uint16_t partNumber(Model model);
// The head's fan in masterMode `mode` (kLowFrequency or kHighFrequency):
// the oculus_<model>_lf/_hf preset (sonar/presets.cpp cites each value).
// Its maxRange is the mode's longest range. Throws std::invalid_argument for another mode.
sonar::FlsConfig modeFan(Model model, std::uint8_t mode);

}  // namespace sonarsim::heads::oculus
