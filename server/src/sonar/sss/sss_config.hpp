// Parameters of a side-scan sonar (SSS) and how one of its pings is made:
// two fan beams, port and starboard, each narrow along-track and wide
// across-track, looking abeam and depressed by the tilt.
//
// A channel is an FLS ping with a single beam (channelConfig), rendered at
// the sonar pose turned abeam and pitched down (channelPose). Both channels
// are rendered at the same pose, one ping of the vehicle; sideScanPing puts
// them in one frame of two beams: beam 0 port (azimuth −π/2), beam 1
// starboard (+π/2), each a line of bins in slant range.
//
// Geometry, in the sonar frame (FLU): a channel's beam axis points abeam,
// `tilt` below the horizontal. The beam covers ±horizontalBeamwidth/2 about
// the across-track vertical plane and ±verticalBeamwidth/2 about its axis in
// that plane: depressions from tilt − vbw/2 to tilt + vbw/2. Over a flat
// seabed at altitude h the near edge of the beam meets the seabed at slant
// range h / sin(tilt + vbw/2) (if that is below 90°), the far edge at
// h / sin(tilt − vbw/2) (if tilt > vbw/2; else it never does). With the beam
// pattern on (acoustics.beam_pattern) the field is rendered out to the first
// nulls of the vertical pattern, which for the usual 40–60° beams reach
// nadir: the first return is then at the altitude itself.
#pragma once

#include <functional>

#include "acoustics/constants.hpp"
#include "geometry/pose.hpp"
#include "sonar/fls_config.hpp"
#include "sonar/sonar_frame.hpp"

namespace sonarsim::sonar {

// Valid ranges of each field; validate() names the field that is out of them.
struct SssLimits {
    static constexpr double kMinBeamWidth = deg2rad(0.1);   // as an FLS's narrowest field
    static constexpr double kMaxBeamWidth = deg2rad(90.0);  // one pinhole view
    static constexpr double kMaxTilt = deg2rad(90.0);       // straight down
};

// Generic defaults, not those of a particular head: a 1° × 50° fan tilted
// 20° down, typical of towfish in the 400–500 kHz band; 1000 bins over
// 50 m. Output fields (gain, seed, dtype, dB window, acoustics, render
// size) are the FlsConfig's that channelConfig is given, as an MSIS's are.
struct SssConfig {
    double horizontalBeamwidth = deg2rad(1.0);  // rad, −3 dB, along-track
    double verticalBeamwidth = deg2rad(50.0);   // rad, −3 dB, across-track (true elevation about the beam axis)
    double tilt = deg2rad(20.0);                // rad, beam axis below the horizontal; positive down
    int bins = 1000;
    double minRange = 0.0;                               // m, slant range
    double maxRange = 50.0;                              // m, slant range
    double soundSpeed = acoustics::kSoundSpeedSeawater;  // m/s
    double frequency = 450e3;                            // Hz, carrier
    double maxPingRate = 15.0;                           // Hz, cap on the ping rate (as FlsConfig's)

    double binLength() const { return (maxRange - minRange) / bins; }
};

// Throws ConfigError("<field>: ...") for the first invalid field, as an
// SSS's config names it: the SSS kind's field table (sonar/sss/sss_kind.cpp).
void validate(const SssConfig& config);

// Beam order in frames.
enum class SssChannel { Port = 0, Starboard = 1 };

// −π/2 for port, +π/2 for starboard (azimuth is positive to starboard).
double channelAzimuth(SssChannel channel);

// The one-beam FlsConfig that renders one channel: fov = the horizontal
// beamwidth, beams = 1, aperture = the vertical beamwidth, the same bins,
// ranges, sound speed, frequency and ping-rate cap. Fields an SSS does not
// set (gain, seed, render size, dtype, dB window, acoustics) are `base`'s.
FlsConfig channelConfig(const SssConfig& config, FlsConfig base = {});
// The inverse: `config` with the fields it shares with its channel taken
// from `channel` (fov → horizontal beamwidth, aperture → vertical beamwidth;
// bins, ranges, sound speed, frequency, ping-rate cap).
SssConfig withChannel(SssConfig config, const FlsConfig& channel);

// Where a channel renders from: the sonar turned abeam about its z axis,
// then pitched down by the tilt about its own y axis (FLU: positive pitch
// points x down): sonarPose * Pose(0, 0, 0, 0, 0, −azimuth) * Pose(0, 0, 0, 0, tilt, 0).
Pose channelPose(const Pose& sonarPose, const SssConfig& config, SssChannel channel);

// One ping: `renderChannel(pose)` renders channelConfig's beam at a pose
// (port first, then starboard); the result is one frame of two beams at
// `sonarPose`, with azimuths −π/2 and +π/2 and each channel's line as its
// beam. Throws std::logic_error if a channel frame is not one beam of equal bins.
SonarFrame sideScanPing(const SssConfig& config, const Pose& sonarPose,
                        const std::function<SonarFrame(const Pose&)>& renderChannel);

}  // namespace sonarsim::sonar
