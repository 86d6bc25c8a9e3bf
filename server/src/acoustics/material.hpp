// What a surface does to sound: its backscatter law, from its material.
// Equations and sources: MODEL.md, "Materials".
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace sonarsim::acoustics {

struct Material {
    std::string name;
    // Lambert parameter μ of the diffuse part, σ = μ cos²ψ. Unset: R², the
    // power reflection coefficient of the impedances (HoloOcean's rule).
    std::optional<double> lambertMu;
    std::optional<double> density;     // kg/m³; with soundSpeed, the impedance ρc
    std::optional<double> soundSpeed;  // m/s, compressional
    // RMS facet slope (rad) of the Kirchhoff facet term R² K(ψ); 0: none.
    double roughness = 0.0;
};

// Rayleigh's normal-incidence reflection coefficient of a wave in medium 1
// meeting medium 2: (Z2 − Z1) / (Z2 + Z1), Z = ρc (Kinsler et al. §6.2).
double reflectionCoefficient(double z1, double z2);

// Kirchhoff facet backscatter per unit area and solid angle of a surface
// with Gaussian facet slopes of RMS slope δ (rad) and normal-incidence
// reflection coefficient R: R² / (8π δ² cos⁴ψ) · exp(−tan²ψ / (2δ²))
// (Jackson & Richardson, "High-Frequency Seafloor Acoustics", 2007, the
// Kirchhoff approximation). 0 for δ = 0.
double facetBackscatter(double reflection, double rmsSlope, double cosIncidence);

// The material's backscatter law, ready for the binner: the echo energy of
// a patch seen through solid angle dΩ at incidence ψ, after the 20 log r
// gain, is σ(ψ) dΩ / cos ψ (MODEL.md, "Backscatter").
class SurfaceLaw {
public:
    // Throws std::invalid_argument naming the material's bad field.
    SurfaceLaw(const Material& material, double waterImpedance);
    // A bare Lambert μ, for a visual that gives only <sonarsim:reflectivity>.
    explicit SurfaceLaw(double lambertMu);

    // Inline: the binner calls it for every tap.
    double patchEnergy(double cosIncidence, double solidAngle) const {
        const double diffuse = mu_ * cosIncidence * solidAngle;  // σ dΩ / cos ψ with σ = μ cos²ψ
        if (roughness_ == 0.0) return diffuse;
        return diffuse + (cosIncidence > 0.0
                              ? facetBackscatter(reflection_, roughness_, cosIncidence) * solidAngle / cosIncidence
                              : 0.0);
    }
    double lambertMu() const { return mu_; }
    double reflection() const { return reflection_; }

private:
    double mu_ = 0.0;
    double reflection_ = 0.0;
    double roughness_ = 0.0;
};

// Sea water's impedance for the reflection coefficient: ρ_w c with ρ_w the
// density of sea water at 10 °C, 35 ppt, the surface (EOS-80: 1026.95 kg/m³).
double seawaterImpedance(double soundSpeed);

// The built-in materials: sand, silt, mud, gravel, rock, steel, concrete,
// each value with its source in material.cpp.
const std::vector<Material>& builtinMaterials();

// Throws std::invalid_argument("<name>.<field>: ...") for a value out of range.
void validate(const Material& material);

}  // namespace sonarsim::acoustics
