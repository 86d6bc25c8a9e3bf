// Which terms of the acoustic model a sonar uses, and their parameters.
// Every term can be switched off; a sonar pays only for the ones it has on
// (MODEL.md, "Cost"). YAML: a sonar's `acoustics:` map, keys as below.
#pragma once

#include <optional>
#include <string>

#include "acoustics/absorption.hpp"
#include "acoustics/propagation.hpp"
#include "acoustics/sound_speed_profile.hpp"

namespace sonarsim::acoustics {

// How a frame is made of the G-buffer. Physical: the model of MODEL.md.
// Cerqueira2016: Cerqueira et al.'s formula, to compare with it (MODEL.md,
// "The Cerqueira simulator's formula"); the physical terms are then not used.
enum class EchoLaw { Physical, Cerqueira2016 };

// "physical" or "cerqueira2016"; throws std::invalid_argument naming the choices.
EchoLaw parseEchoLaw(const std::string& text);

struct AcousticConfig {
    EchoLaw law = EchoLaw::Physical;  // law: physical | cerqueira2016
    bool absorption = true;  // absorption: Francois–Garrison at the carrier frequency (cerqueira2016: Ainslie–McColm)
    Water water;             // water: {temperature, salinity, depth, ph}
    Tvg tvg = Tvg::Spreading20;          // tvg: off | 20log | 40log
    bool beamPattern = false;            // beam_pattern: sinc² side lobes across beams
    double sideLobeFloorDb = -40.0;      // side_lobe_floor_db: neighbours below this are left out
    double pulseLength = 0.0;            // pulse_length: s; 0 = an impulse (no range blur)
    bool speckle = false;                // speckle: Rayleigh, frozen in world cells
    double speckleCell = 0.005;          // speckle_cell: m, the size of one scatterer's cell
    std::optional<double> noiseFloorDb;  // noise_floor_db: mean noise energy per bin, dB re the source; unset = none
    double gainNoiseDb = 0.0;            // gain_noise_db: σ of a per-ping gain, dB; 0 = none
    // The water column (MODEL.md, "The water column" and "Refraction").
    std::optional<SoundSpeedProfile> profile;  // water.profile or water.profile_file; unset: one speed everywhere
    std::optional<double> surfaceZ;            // surface.z: the sea surface's world height, m; depths are below it
    bool refraction = true;                    // refraction: rays bend through the profile (a uniform one bends none)
    double refractionMaxEdge = 4.0;            // refraction_max_edge: m; longer triangle edges are split for the warp
    // Paths that bounce off the sea surface and the seabed (MODEL.md, "Multipath").
    // multipath.order: bounces a leg may take: 0 (off), 1 (the surface), 2 (also the seabed, then the surface)
    int multipathOrder = 0;
    double surfaceRoughness = 0.0;  // surface.roughness: RMS wave height σ, m
    // surface.wind_speed: m/s; the surface's own echo (Chapman–Harris, MODEL.md "Reverberation"); unset = none
    std::optional<double> surfaceWindSpeed;
    // seabed: the flat seabed that order-2 legs bounce off.
    struct SeabedPlane {
        double z = 0.0;                 // seabed.z: its world height, m, below surface.z
        std::string material = "sand";  // seabed.material: a material with density and sound_speed
        double density = 0.0;           // kg/m³ and m/s, the material's, filled in from its name
        double soundSpeed = 0.0;
        double roughness = 0.0;  // seabed.roughness: RMS height σ, m
    };
    std::optional<SeabedPlane> seabed;
    // volume_scattering_db: S_v, dB re 1 m⁻¹ (per m³ and steradian); unset = no volume reverberation
    std::optional<double> volumeScatteringDb;
};

// Throws std::invalid_argument("<key>: ...") for the first value out of range.
void validate(const AcousticConfig& config);

}  // namespace sonarsim::acoustics
