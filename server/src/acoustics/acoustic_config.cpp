#include "acoustics/acoustic_config.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace sonarsim::acoustics {

namespace {
void within(const char* key, double v, double lo, double hi, const char* unit) {
    if (v >= lo && v <= hi) return;  // also refuses NaN
    std::ostringstream s;
    s << key << ": must be within [" << lo << ", " << hi << "]" << unit << ", got " << v;
    throw std::invalid_argument(s.str());
}
}  // namespace

EchoLaw parseEchoLaw(const std::string& text) {
    if (text == "physical") return EchoLaw::Physical;
    if (text == "cerqueira2016") return EchoLaw::Cerqueira2016;
    throw std::invalid_argument("expected physical or cerqueira2016, got '" + text + "'");
}

void validate(const AcousticConfig& c) {
    // The ranges of natural sea water: Mackenzie's and Francois–Garrison's fits hold there.
    within("water.temperature", c.water.temperature, -2.0, 40.0, " °C");
    within("water.salinity", c.water.salinity, 0.0, 45.0, " ppt");
    within("water.depth", c.water.depth, 0.0, 12000.0, " m");
    within("water.ph", c.water.pH, 6.0, 9.0, "");
    within("side_lobe_floor_db", c.sideLobeFloorDb, -120.0, -3.0, " dB");
    within("pulse_length", c.pulseLength, 0.0, 0.1, " s");
    within("speckle_cell", c.speckleCell, 1e-4, 1.0, " m");
    if (c.noiseFloorDb) within("noise_floor_db", *c.noiseFloorDb, -300.0, 0.0, " dB");
    within("gain_noise_db", c.gainNoiseDb, 0.0, 20.0, " dB");
    within("refraction_max_edge", c.refractionMaxEdge, 0.05, 100.0, " m");
    if (c.surfaceZ && !std::isfinite(*c.surfaceZ)) throw std::invalid_argument("surface.z: must be finite");
    within("surface.roughness", c.surfaceRoughness, 0.0, 10.0, " m");
    // The ocean's measured S_v spans about −100 to −40 dB (Urick §8.2); the bounds leave margin.
    if (c.volumeScatteringDb) within("volume_scattering_db", *c.volumeScatteringDb, -150.0, -20.0, " dB");
    if (c.multipathOrder < 0 || c.multipathOrder > 2)
        throw std::invalid_argument(
            "multipath.order: must be 0 (off), 1 (the surface) or 2 (also the seabed, then the surface), got " +
            std::to_string(c.multipathOrder));
    if (c.multipathOrder > 0 && !c.surfaceZ)
        throw std::invalid_argument("multipath.order: paths bounce off the sea surface; give surface: {z: ...}");
    // Chapman and Harris fitted winds up to about 30 knots; 30 m/s leaves margin.
    if (c.surfaceWindSpeed) {
        within("surface.wind_speed", *c.surfaceWindSpeed, 0.1, 30.0, " m/s");
        if (!c.surfaceZ) throw std::invalid_argument("surface.wind_speed: the surface's echo needs its z");
        if (c.profile && c.refraction && !c.profile->isoSpeed())
            throw std::invalid_argument(
                "surface.wind_speed: the surface's echo is not supported through a layered profile yet; set "
                "refraction: false");
    }
    if (c.multipathOrder == 2 && !c.seabed)
        throw std::invalid_argument("multipath.order: 2 bounces off the seabed too; give seabed: {z: ...}");
    if (c.seabed) {
        if (!std::isfinite(c.seabed->z)) throw std::invalid_argument("seabed.z: must be finite");
        if (c.surfaceZ && !(c.seabed->z < *c.surfaceZ))
            throw std::invalid_argument("seabed.z: must be below surface.z (" + std::to_string(*c.surfaceZ) +
                                        "), got " + std::to_string(c.seabed->z));
        within("seabed.roughness", c.seabed->roughness, 0.0, 10.0, " m");
        if (!(c.seabed->density > 0.0 && c.seabed->soundSpeed > 0.0))
            throw std::invalid_argument("seabed.material: '" + c.seabed->material +
                                        "' needs density and sound_speed (its reflection coefficient)");
    }
    // Image sources hold for straight rays; a bent ray's bounce is not a mirror image.
    if (c.multipathOrder > 0 && c.profile && c.refraction && !c.profile->isoSpeed())
        throw std::invalid_argument(
            "multipath.order: not supported through a layered profile yet; set refraction: false or multipath order 0");
    // A profile's depths are measured down from the surface, which must then be placed.
    if (c.profile && c.refraction && !c.profile->isoSpeed() && !c.surfaceZ)
        throw std::invalid_argument(
            "water.profile: its depths are below the sea surface; give surface: {z: <the surface's world height>}, "
            "or refraction: false");
}

}  // namespace sonarsim::acoustics
