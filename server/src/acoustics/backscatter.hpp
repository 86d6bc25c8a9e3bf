// Backscatter of a surface patch. Pure functions of numbers.
#pragma once

namespace sonarsim::acoustics {

// Echo intensity, relative to the source level, of the surface patch seen
// through a solid angle `solidAngle` (sr), after a 20·log10(R) time-varied
// gain and without absorption.
//
// Lambert's law gives a backscattering cross-section per unit area of
// μ·cos²ψ (Urick, "Principles of Underwater Sound", 3rd ed., §8.4), with ψ
// the incidence angle from the normal and μ the Lambert parameter. The patch
// has area r²·dΩ / cos ψ, and two-way spherical spreading divides by r⁴:
//   I = μ cos²ψ · r² dΩ / cos ψ / r⁴ = μ cos ψ dΩ / r²,
// which the 20·log10(R) gain (×r²) turns into μ cos ψ dΩ.
constexpr double lambertPatchIntensity(double mu, double cosIncidence, double solidAngle) {
    return mu * cosIncidence * solidAngle;
}

}  // namespace sonarsim::acoustics
