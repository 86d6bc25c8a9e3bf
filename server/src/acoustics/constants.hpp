// Physical constants of sea water used as defaults. Each cites its source.
#pragma once

namespace sonarsim::acoustics {

// Nominal sound speed in sea water, m/s. 1500 m/s is the conventional
// reference value (Urick, "Principles of Underwater Sound", 3rd ed., §5.1;
// e.g. Mackenzie 1981 gives 1507 m/s at 15 °C, 35 ppt, 10 m).
constexpr double kSoundSpeedSeawater = 1500.0;

// Physically possible sound speeds in natural waters, m/s: fresh water near
// 0 °C is ~1402 m/s and warm deep sea water stays below ~1600 m/s
// (Mackenzie 1981, J. Acoust. Soc. Am. 70(3):807). The bounds leave margin.
constexpr double kMinSoundSpeed = 1300.0;
constexpr double kMaxSoundSpeed = 1800.0;

// Density of sea water at 10 °C, 35 ppt and the surface, kg/m³ (EOS-80,
// UNESCO 1981), the water side of every impedance and density ratio.
constexpr double kSeawaterDensity = 1026.95;

}  // namespace sonarsim::acoustics
