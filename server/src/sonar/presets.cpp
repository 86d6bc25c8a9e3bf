#include "sonar/presets.hpp"

#include <algorithm>

#include "acoustics/beam_pattern.hpp"
#include "sonar/msis/msis_kind.hpp"
#include "sonar/sonar_kind.hpp"

namespace sonarsim::sonar {

namespace {

// Cerqueira et al. 2017 (docs/cerqueira.md):
// - FLS 120° × 20°, 256 beams, 500 bins, 50 m: the paper's FLS experiment (§0);
// - MSIS: MsisConfig's defaults are already the paper's (§6);
// - 1497 m/s: Rock base-types' speed of sound, which the decode used (§4);
// - 300 kHz, 25 °C, salinity 0, pH 8: the orogen tasks' attenuation defaults (§5);
// - bins from 0 m: the Cerqueira simulator's bins span [0, range] (§4).
void cerqueira2016Common(SonarSpec& spec) {
    auto& a = spec.fls.acoustics;
    a.law = acoustics::EchoLaw::Cerqueira2016;
    a.absorption = true;
    a.water.temperature = 25.0;
    a.water.salinity = 0.0;
    a.water.pH = 8.0;
    spec.fls.soundSpeed = 1497.0;
    spec.fls.frequency = 300e3;
    spec.fls.minRange = 0.0;
}

void cerqueira2016Fls(SonarSpec& spec) {
    cerqueira2016Common(spec);
    auto& f = spec.fls;
    f.fovHorizontal = deg2rad(120.0);
    f.apertureVertical = deg2rad(20.0);
    f.beams = 256;
    f.bins = 500;
    f.maxRange = 50.0;
}

// A real imaging head: its geometry, its receive beams, and its side lobes
// (the beam pattern on, which is what makes it look like one).
void realHead(FlsConfig& f, double frequency, double fovDeg, double apertureDeg, int beams, double beamWidthDeg,
              double maxPingRate) {
    f.frequency = frequency;
    f.fovHorizontal = deg2rad(fovDeg);
    f.apertureVertical = deg2rad(apertureDeg);
    f.beams = beams;
    f.receiveBeamWidth = deg2rad(beamWidthDeg);
    f.maxPingRate = maxPingRate;
    f.acoustics.beamPattern = true;
}

// Blueprint Subsea Oculus M750d, a dual-frequency FLS. Sources:
// [M] Oculus M-Series User Manual (Blueprint Subsea), §1: "a sector up to
//     130° horizontally and 20° vertically depending on the selected frequency mode".
// [H] Oculus.h of Blueprint's SDK (as shipped in liboculus): OSS_MAX_BEAMS = 512;
//     pingRateHighest = 40 Hz; OculusSonarInfo: LF up to 120 m, HF up to 40 m
//     for every part it does not list (the M750d is not listed).
// [D] Blueprint Subsea's M750d datasheet: 750 kHz and 1.2 MHz; 1° angular
//     resolution at 750 kHz; 80° horizontal at 1.2 MHz. These three are NOT in
//     any reference of this project (no copy was at hand); check them
//     against the datasheet before relying on them.
// LF: 750 kHz [D], 130° × 20° [M], 512 beams [H], 1° beams [D], 120 m [H], 40 Hz [H].
void oculusM750dLf(SonarSpec& spec) {
    realHead(spec.fls, 750e3, 130.0, 20.0, 512, 1.0, 40.0);
    spec.fls.maxRange = 120.0;
}

// HF: 1.2 MHz [D], 80° [D], 512 beams [H], 40 m [H], 40 Hz [H]. The same
// array as LF, so its beam and aperture widths are LF's at 1.2 MHz
// (acoustics::beamwidthAtFrequency): 0.625° × 12.46°, which the datasheet
// rounds to 0.6° and 12°.
void oculusM750dHf(SonarSpec& spec) {
    const double beam = rad2deg(acoustics::beamwidthAtFrequency(deg2rad(1.0), 750e3, 1.2e6));
    const double aperture = rad2deg(acoustics::beamwidthAtFrequency(deg2rad(20.0), 750e3, 1.2e6));
    realHead(spec.fls, 1.2e6, 80.0, aperture, 512, beam, 40.0);
    spec.fls.maxRange = 40.0;
}

// Blueprint Subsea Oculus M1200d, a dual-frequency FLS. Sources: [M] and [H]
// as for the M750d, and
// [C] liboculus include/liboculus/Constants.h (UW-APL, whose driver was
//     tested on an M1200d): 1.2 MHz: 0.6° azimuth × 20° elevation beams;
//     2.1 MHz: 0.4° × 12°. Its ROS driver takes 1.1–1.3 MHz and 2.0–2.2 MHz
//     for the two modes (ENSTA's oculus_ros2 parameters agree: LF 1.2 MHz,
//     HF 2.1 MHz).
// [H] OculusSonarInfo lists partNumberM1200d: LF up to 40 m, HF up to 10 m.
// [X] HF 60° horizontal: NOT in any reference of this project (Blueprint's
//     datasheet figure, recalled); check it before relying on it.
// LF: 1.2 MHz [C], 130° [M] × 20° [C], 512 beams [H], 0.6° beams [C], 40 m [H], 40 Hz [H].
void oculusM1200dLf(SonarSpec& spec) {
    realHead(spec.fls, 1.2e6, 130.0, 20.0, 512, 0.6, 40.0);
    spec.fls.maxRange = 40.0;
}

// HF: 2.1 MHz [C], 60° [X] × 12° [C], 512 beams [H], 0.4° beams [C], 10 m [H], 40 Hz [H].
void oculusM1200dHf(SonarSpec& spec) {
    realHead(spec.fls, 2.1e6, 60.0, 12.0, 512, 0.4, 40.0);
    spec.fls.maxRange = 10.0;
}

// Tritech Gemini 720is. Source: Gemini 720is Imaging Sonar Product Manual,
// Tritech document 0703-SOM-00002, §1.1 and §2.1: 720 kHz; angular
// resolution 1.0° acoustic, 0.25° effective; 120° scanning sector; 20°
// vertical beamwidth; up to 30 Hz. Beams: 480, one per 0.25° of the 120°
// (the manual's beam count was not legible in the copy at hand). Its
// maximum range was not either: max_range stays the config's.
void gemini720is(SonarSpec& spec) { realHead(spec.fls, 720e3, 120.0, 20.0, 480, 1.0, 30.0); }

void ping360(SonarSpec& spec) { setMsis(spec, ping360Config()); }

}  // namespace

MsisConfig ping360Config() {
    MsisConfig c;
    c.beamWidth = deg2rad(2.0);
    c.apertureVertical = deg2rad(25.0);
    c.bins = 1200;
    c.minRange = 0.0;
    c.maxRange = 50.0;
    c.frequency = 750e3;
    c.step = deg2rad(0.9);  // 1 gradian
    c.sectorStart = deg2rad(-180.0);
    c.sectorStop = deg2rad(180.0);
    c.mode = ScanMode::Continuous;
    c.motorStepTime = 2.4 / 400.0;  // 6 ms per gradian
    return c;
}

FlsConfig echoSounderBeam() {
    FlsConfig c;
    c.fovHorizontal = deg2rad(30.0);
    c.apertureVertical = deg2rad(30.0);
    c.beams = 1;
    c.bins = 200;
    c.minRange = 0.0;
    c.maxRange = 30.0;
    c.frequency = 115e3;
    return c;
}

std::vector<Preset> flsPresets() {
    return {{"cerqueira2016", cerqueira2016Fls},  {"oculus_m750d_lf", oculusM750dLf},
            {"oculus_m750d_hf", oculusM750dHf},   {"oculus_m1200d_lf", oculusM1200dLf},
            {"oculus_m1200d_hf", oculusM1200dHf}, {"gemini_720is", gemini720is}};
}

std::vector<Preset> msisPresets() { return {{"cerqueira2016", cerqueira2016Common}, {"ping360", ping360}}; }

void applyPreset(const std::string& name, SonarSpec& spec, const std::string& field) {
    for (const Preset& p : spec.kind->presets())
        if (p.name == name) return p.apply(spec);
    std::string owners;
    std::vector<std::string> known;
    for (const SonarKind* kind : sonarKinds()) {
        for (const Preset& p : kind->presets()) {
            if (p.name == name) owners += (owners.empty() ? "" : " or ") + kind->type();
            if (std::find(known.begin(), known.end(), p.name) == known.end()) known.push_back(p.name);
        }
    }
    if (!owners.empty())
        throw ConfigError(field + ": " + name + " is a preset of an " + owners + " sonar; this sonar is an " +
                          spec.kind->type());
    std::string names;
    for (const auto& n : known) names += (names.empty() ? "" : ", ") + n;
    throw ConfigError(field + ": unknown preset '" + name + "' (known: " + names + ")");
}

FlsConfig presetFls(const std::string& name) {
    SonarSpec spec;
    applyPreset(name, spec, "preset");
    return spec.fls;
}

}  // namespace sonarsim::sonar
