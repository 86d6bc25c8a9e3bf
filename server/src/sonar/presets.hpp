// Named sonar presets: a config's `preset:` key sets these fields before the
// sonar's own keys, which then override them. Each value cites its source.
#pragma once

#include <string>

#include "sonar/msis/msis_config.hpp"
#include "sonar/sonar_kind.hpp"

namespace sonarsim::sonar {

// cerqueira2016 (an FLS or an MSIS): Cerqueira et al.'s setup and its echo
// formula (acoustics::EchoLaw::Cerqueira2016), to compare with the paper.
// ping360 (an MSIS): the Blue Robotics Ping360 (ping360Config() below).
// oculus_m750d_lf, oculus_m750d_hf, oculus_m1200d_lf, oculus_m1200d_hf,
// gemini_720is (FLS): real imaging heads, with their receive beams and the
// beam pattern on (sources in presets.cpp).
// A kind's presets are its SonarKind::presets(); the FLS's and the MSIS's
// are these. Throws ConfigError("<field>: ...") for an unknown name, or
// one of another kind's.
std::vector<Preset> flsPresets();
std::vector<Preset> msisPresets();
void applyPreset(const std::string& name, SonarSpec& spec, const std::string& field);

// An FLS preset over FlsConfig's defaults: what a device head that emulates
// the preset's sonar pings with. Throws ConfigError as applyPreset does.
FlsConfig presetFls(const std::string& name);

// The Blue Robotics Ping360. Where each number comes from:
// - step 1 gradian (0.9°): the head angle is in gradians, 0–399
//   (docs/wire-formats.md §1.3); auto_transmit moves 1–10 grad per ping.
// - 1200 bins: number_of_samples is 200–1200 (§1.3); ping-viewer uses 1200.
// - 750 kHz: ping-viewer's default transmit_frequency (firmware boot: 740).
// - motor 6 ms per gradian: ping-viewer's constant 400 grad / 2400 ms (§1.3).
// - samples start at the transducer: distance_of_bin_i = i · Δt · c / 2 (§1.3), so min_range 0.
// - beam 2° × 25° and 50 m range: Blue Robotics' published specification.
//   They are NOT in docs/wire-formats.md or any reference of this project;
//   check them against the datasheet before relying on them.
MsisConfig ping360Config();

// The Blue Robotics Ping (Ping1D) echo sounder's transducer, one beam: a
// cone. Its mount (pointing down for an altimeter) is the config's. Sources:
// Blue Robotics' Ping Echosounder Sonar User Manual (bluerobotics.com/learn/
// ping-sonar-technical-guide): "a brief 115 kHz acoustic pulse"; "a 30
// meter range, 30 degree beam width". (That manual's later edition gives
// the Ping2: 100 m and 25°.) Bins: the 200 points of a profile message
// (ping-firmware-oss config.h PROFILE_MSG_BUFFER_SIZE; brping's
// ping1d-simulation.py). Ranges from the transducer: scan_start may be 0
// (ping-firmware-oss sonar.h). The beam pattern stays off: a plain cone.
FlsConfig echoSounderBeam();

}  // namespace sonarsim::sonar
