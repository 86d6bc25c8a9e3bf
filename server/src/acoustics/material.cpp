#include "acoustics/material.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "acoustics/constants.hpp"
#include "acoustics/decibels.hpp"

namespace sonarsim::acoustics {

namespace {

constexpr double kPi = 3.141592653589793;

// Sediments and rock: Jensen, Kuperman, Porter & Schmidt, "Computational
// Ocean Acoustics", 2nd ed. (2011), Table 1.3, density ρ_b/ρ_w (ρ_w = 1 g/cm³)
// and compressional speed c_p (c_w = 1500 m/s): clay 1.5, 1500; silt 1.7,
// 1575; sand 1.9, 1650; gravel 2.0, 1800; basalt 2.7, 5250 ("rock").
// Their diffuse backscatter: Lambert's law with μ = −27 dB, Mackenzie's
// measured value (J. Acoust. Soc. Am. 33:1498, 1961), the classic default;
// real seabeds range widely about it, so tune μ per site.
// Steel: density 7850 kg/m³ (EN 1991-1-1, Table A.4: 77.0–78.5 kN/m³),
// compressional speed 5960 m/s (CRC Handbook of Chemistry and Physics,
// "Speed of sound in various media": iron, Armco, v_l). Concrete: 2400 kg/m³
// (EN 1991-1-1, Table A.1, normal weight: 24 kN/m³), 4000 m/s (Whitehurst,
// J. Am. Concr. Inst. 47, 1951: 3.5–4.5 km/s is "good" concrete; its middle).
// Rock, steel and concrete have no measured μ here: their diffuse part is R².
const double kMackenzieMu = dbToPowerRatio(-27.0);

}  // namespace

double reflectionCoefficient(double z1, double z2) { return (z2 - z1) / (z2 + z1); }

double facetBackscatter(double reflection, double rmsSlope, double cosIncidence) {
    if (!(rmsSlope > 0.0) || !(cosIncidence > 0.0)) return 0.0;
    const double c2 = cosIncidence * cosIncidence;
    const double tan2 = (1.0 - c2) / c2;
    const double s2 = rmsSlope * rmsSlope;
    return reflection * reflection / (8.0 * kPi * s2 * c2 * c2) * std::exp(-tan2 / (2.0 * s2));
}

double seawaterImpedance(double soundSpeed) { return kSeawaterDensity * soundSpeed; }

void validate(const Material& m) {
    const auto fail = [&](const char* field, const std::string& what, double got) {
        std::ostringstream s;
        s << m.name << "." << field << ": " << what << ", got " << got;
        throw std::invalid_argument(s.str());
    };
    if (m.lambertMu && !(*m.lambertMu >= 0.0 && *m.lambertMu <= 1.0))
        fail("lambert_mu", "must be within [0, 1]", *m.lambertMu);
    if (m.density && !(*m.density > 0.0 && *m.density <= 25000.0))
        fail("density", "must be within (0, 25000] kg/m³", *m.density);
    if (m.soundSpeed && !(*m.soundSpeed > 0.0 && *m.soundSpeed <= 20000.0))
        fail("sound_speed", "must be within (0, 20000] m/s", *m.soundSpeed);
    if (m.density.has_value() != m.soundSpeed.has_value())
        throw std::invalid_argument(m.name + ": density and sound_speed go together (the impedance ρc)");
    if (!m.lambertMu && !m.density)
        throw std::invalid_argument(m.name + ": needs lambert_mu, or density and sound_speed");
    if (!(m.roughness >= 0.0 && m.roughness <= 1.0)) fail("roughness", "must be within [0, 1] rad", m.roughness);
    if (m.roughness > 0.0 && !m.density)
        throw std::invalid_argument(m.name +
                                    ": roughness needs density and sound_speed (the facet term is R²-weighted)");
}

SurfaceLaw::SurfaceLaw(const Material& m, double waterImpedance) : roughness_(m.roughness) {
    validate(m);
    if (m.density) reflection_ = reflectionCoefficient(waterImpedance, *m.density * *m.soundSpeed);
    mu_ = m.lambertMu ? *m.lambertMu : reflection_ * reflection_;
}

SurfaceLaw::SurfaceLaw(double lambertMu) : mu_(lambertMu) {}

const std::vector<Material>& builtinMaterials() {
    static const std::vector<Material> table{
        {"sand", kMackenzieMu, 1900.0, 1650.0, 0.0},     {"silt", kMackenzieMu, 1700.0, 1575.0, 0.0},
        {"mud", kMackenzieMu, 1500.0, 1500.0, 0.0},      {"gravel", kMackenzieMu, 2000.0, 1800.0, 0.0},
        {"rock", std::nullopt, 2700.0, 5250.0, 0.0},     {"steel", std::nullopt, 7850.0, 5960.0, 0.0},
        {"concrete", std::nullopt, 2400.0, 4000.0, 0.0},
    };
    return table;
}

}  // namespace sonarsim::acoustics
