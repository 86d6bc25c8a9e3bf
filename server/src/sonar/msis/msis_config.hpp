// Parameters of a mechanical scanning imaging sonar (MSIS): one beam on a
// head that a motor turns step by step about the sonar's z axis.
//
// A ping is an FLS ping with a single beam (beamConfig), rendered at the
// sonar pose turned to the head angle (headPose in sonar/msis/scan_schedule.hpp).
// Angles follow the project's conventions: azimuth positive to starboard
// (clockwise seen from above), 0 = the sonar's x axis (forward).
#pragma once

#include <string>

#include "acoustics/constants.hpp"
#include "geometry/pose.hpp"
#include "sonar/fls_config.hpp"

namespace sonarsim::sonar {

// Valid ranges of each field; validate() names the field that is out of them.
struct MsisLimits {
    static constexpr double kMinBeamWidth = deg2rad(0.1);
    static constexpr double kMaxBeamWidth = deg2rad(90.0);  // one pinhole view
    static constexpr double kMaxStep = deg2rad(90.0);
    static constexpr double kMaxMotorStepTime = 10.0;  // s
};

// Continuous: the head turns starboard-wards for ever, a full circle every
// 2π / step pings, from sectorStart (sectorStop is not used). Sector: it
// sweeps sectorStart → sectorStop and back, and so on.
enum class ScanMode { Continuous, Sector };

// Defaults: the MSIS experiment of Cerqueira et al. (Cerqueira et al. 2017,
// §IV; docs/cerqueira.md §0 and §6): a 3° × 35° beam,
// 500 bins, a 360° scan with a motor step of 1.8° (the orogen
// ScanningSonarTask defaults: motor_step 1.8°, continuous = true), and the
// orogen range of 50 m. Cerqueira et al. state no carrier for the MSIS: 300 kHz
// is orogen's default frequency (docs/cerqueira.md §5). It models no motor
// time either, so motorStepTime is 0 (set it for a real head).
struct MsisConfig {
    double beamWidth = deg2rad(3.0);          // rad, horizontal beamwidth
    double apertureVertical = deg2rad(35.0);  // rad, vertical beamwidth (true elevation)
    int bins = 500;
    double minRange = 0.5;                               // m
    double maxRange = 50.0;                              // m
    double soundSpeed = acoustics::kSoundSpeedSeawater;  // m/s
    double frequency = 300e3;                            // Hz, carrier
    double step = deg2rad(1.8);                          // rad, head motion per ping
    double sectorStart = deg2rad(-180.0);                // rad, first angle; in [-π, π]
    double sectorStop = deg2rad(180.0);                  // rad, in (sectorStart, sectorStart + 2π]
    ScanMode mode = ScanMode::Continuous;
    double motorStepTime = 0.0;  // s the motor takes per step
    double maxPingRate = 15.0;   // Hz, cap on the ping rate (as FlsConfig's)

    double binLength() const { return (maxRange - minRange) / bins; }
    // The round trip to max_range: how long the head listens after a ping.
    double echoTime() const { return 2.0 * maxRange / soundSpeed; }
};

// Throws ConfigError("<field>: ...") for the first invalid field, as an
// MSIS's config names it: the MSIS kind's field table and checks
// (sonar/msis/msis_kind.cpp).
void validate(const MsisConfig& config);

// The one-beam FlsConfig that renders one ping of this head: fov = the
// horizontal beamwidth, beams = 1, the same aperture, bins, ranges, sound
// speed, frequency and ping-rate cap. Fields a head does not set (gain,
// seed, render size, dtype, dB window) are those of `base`.
FlsConfig beamConfig(const MsisConfig& config, FlsConfig base = {});
// The inverse: `config` with the fields it shares with its beam taken from
// `beam` (fov → beamWidth; aperture, bins, ranges, sound speed, frequency,
// ping-rate cap). Where an update that speaks in beam terms meets the MSIS.
MsisConfig withBeam(MsisConfig config, const FlsConfig& beam);

// "continuous" or "sector"; throws ConfigError naming `field` otherwise.
ScanMode parseScanMode(const std::string& text, const std::string& field);

}  // namespace sonarsim::sonar
