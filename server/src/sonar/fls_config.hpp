// Parameters of a forward-looking (multibeam imaging) sonar.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "acoustics/acoustic_config.hpp"
#include "acoustics/constants.hpp"
#include "geometry/pose.hpp"

namespace sonarsim::sonar {

class ConfigError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

// Throws ConfigError("<field>: <what>, got <got>"), the form every config check uses.
[[noreturn]] void failField(const std::string& field, const std::string& what, double got);

// Valid ranges of each field; validate() names the field that is out of them.
struct FlsLimits {
    static constexpr int kMaxBeams = 2048;
    static constexpr int kMaxBins = 16384;
    static constexpr double kMinFov = deg2rad(0.1);
    static constexpr double kMaxFov = deg2rad(360.0);
    static constexpr double kMaxAperture = deg2rad(120.0);
    static constexpr double kMinBeamWidth = deg2rad(0.01);  // receive beam, −3 dB
    static constexpr double kMaxBeamWidth = deg2rad(90.0);
    static constexpr double kMaxRange = 1000.0;  // m; beyond any imaging sonar
    static constexpr int kMaxRenderSize = 8192;
    static constexpr double kWidestView = deg2rad(120.0);  // a pinhole view; its edge columns are 4× the centre's
    static constexpr int kMaxViews = 64;
    static constexpr double kMinFrequency = 1e3;    // Hz
    static constexpr double kMaxFrequency = 10e6;   // Hz; above every imaging sonar
    static constexpr double kMaxGainDb = 200.0;     // |gain|
    static constexpr double kMinPingRate = 1e-3;    // Hz; slower is a stopped sonar
    static constexpr double kMaxPingRate = 1000.0;  // Hz
};

// Sample type of frames on the wire; f32 is the frame itself, u8 and u16
// are dB quantised over [dbMin, dbMax], f32_db is dB clamped to it.
enum class SampleType { F32, U16, U8, F32Db };

struct RenderSize {
    int width = 0;
    int height = 0;
};

struct FlsConfig {
    double fovHorizontal = deg2rad(120.0);    // rad, total horizontal field
    double apertureVertical = deg2rad(20.0);  // rad, total true-elevation aperture
    int beams = 256;
    int bins = 500;
    double minRange = 0.5;                               // m
    double maxRange = 50.0;                              // m
    double soundSpeed = acoustics::kSoundSpeedSeawater;  // m/s
    std::optional<RenderSize> renderSize;                // per view; automatic when empty
    std::optional<int> views;  // views the field is split into; automatic (≤ 90° each) when empty
    // The Cerqueira simulator's FLS example configuration (docs/cerqueira.md) runs at 350 kHz.
    double frequency = 350e3;   // Hz, carrier
    double gainDb = 0.0;        // applied to the echo energy
    std::uint64_t seed = 0;     // for speckle and noise (acoustics)
    double maxPingRate = 15.0;  // Hz, cap on the realtime rate (below c / 2R)
    SampleType sampleType = SampleType::F32;
    double dbMin = -100.0;                // dB re the source level, u8/u16 code 0
    double dbMax = -20.0;                 // dB, the top code
    acoustics::AcousticConfig acoustics;  // the echo model's terms; all but absorption and 20log TVG off
    // rad, −3 dB azimuth width of each receive beam. Real heads space their
    // beams closer than they are wide (a Gemini 720is: 1.0° beams every
    // 0.25°); unset, a beam is as wide as its spacing. Used by the beam
    // pattern (acoustics.beam_pattern) and reported in frames.
    std::optional<double> receiveBeamWidth;

    double beamSpacing() const { return fovHorizontal / beams; }
    double beamWidth() const { return receiveBeamWidth.value_or(beamSpacing()); }
    // The vertical field that is rendered: the aperture, or with the beam
    // pattern on, out to the first nulls of the vertical pattern (at most 160°).
    double renderedAperture() const;
    // The two-way vertical pattern at true elevation `elevation`: 1 without
    // the beam pattern, else b(el)², b the line-aperture pattern whose −3 dB
    // width is the aperture (acoustics/beam_pattern.hpp).
    double verticalWeight(double elevation) const;
    double binLength() const { return (maxRange - minRange) / bins; }
    // The fastest the head can ping: one round trip to max_range, capped.
    double pingRate() const { return std::min(soundSpeed / (2.0 * maxRange), maxPingRate); }
};

// The same views, beam taps and bins (the beam pattern widens the views and
// weights the taps), and the same water column, surface and multipath
// (what the renderer draws, and the warp's assumed speed): what a new
// renderer and binner would be built for. Other fields (frequency, gain,
// output) can change in place.
bool sameGeometry(const FlsConfig& a, const FlsConfig& b);

// Throws ConfigError("<field>: ...") for the first invalid field, as an
// FLS's config names it: each field's limits (the FLS kind's field table,
// sonar/fls/fls_kind.cpp), then checkBeam.
void validate(const FlsConfig& config);
// What spans fields of a beam, whatever kind it belongs to: a receive beam
// no wider than the fan, max_range above min_range, the dB window, the
// acoustic terms, enough views for the fan, the render size.
void checkBeam(const FlsConfig& config);

// "f32", "u16", "u8", "f32_db"; throws ConfigError naming `field` otherwise.
SampleType parseSampleType(const std::string& text, const std::string& field);

}  // namespace sonarsim::sonar
