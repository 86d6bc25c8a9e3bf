// Paths that bounce off a flat sea surface, and off a flat seabed below it,
// by the image-source method: each leg of a path is a straight line from
// the sonar to the scatterer's image (MODEL.md, "Multipath"). Pure functions
// of a scatterer's geometry; straight rays.
#pragma once

#include <optional>

namespace sonarsim::acoustics {

// The sea surface's coherent reflection coefficient, in magnitude, for a
// ray of grazing angle θ (sin θ given) at frequency f over waves of RMS
// height σ: |R| = exp(−2 (k σ sin θ)²), k = 2π f / c, the Rayleigh
// roughness parameter's Kirchhoff form (Eckart 1953, J. Acoust. Soc. Am.
// 25(3):566). A flat surface (σ = 0) reflects all: |R| = 1, a pressure
// release whose sign no energy sum sees.
double surfaceReflection(double frequency, double soundSpeed, double roughness, double sinGrazing);

// A flat fluid seabed's reflection coefficient, in magnitude: Rayleigh's
// |(m sin θ − √(1/ν² − cos²θ)) / (m sin θ + √(1/ν² − cos²θ))|, m = ρ_b/ρ_w,
// ν = c_b/c_w, and 1 below the critical angle, where the root is imaginary
// (Jensen, Kuperman, Porter & Schmidt, "Computational Ocean Acoustics",
// 2nd ed., 2011, ch. 1, the Rayleigh reflection coefficient; a lossless
// sediment). At normal incidence it is (Z_b − Z_w) / (Z_b + Z_w).
double rayleighReflection(double densityRatio, double speedRatio, double sinGrazing);

// Which bounces a leg takes between the sonar and the scatterer, the image
// it is a straight line to:
//   Direct         none;
//   Surface        the sea surface (the image mirrored in it);
//   SeabedSurface  the seabed, then the surface (the image shifted 2 D
//                  down, D the water's depth): a seabed point seen again
//                  after a round trip of the water column.
// A leg whose last bounce is the seabed is not made: for a scatterer on
// the seabed it runs along the seabed, which no specular ray does.
enum class Image { Direct, Surface, SeabedSurface };

struct Seabed {
    double depth = 0.0;         // m below the surface
    double densityRatio = 1.0;  // ρ_b / ρ_w
    double speedRatio = 1.0;    // c_b / c_w
    double roughness = 0.0;     // m RMS height, the coherent loss as at the surface
};

struct Waveguide {
    double sonarDepth = 0.0;  // m below the surface
    double frequency = 0.0;   // Hz
    double soundSpeed = 1500.0;
    double surfaceRoughness = 0.0;  // m RMS wave height
    std::optional<Seabed> seabed;   // needed by SeabedSurface legs
};

// The depth of a scatterer's image, and back: Direct d, Surface −d,
// SeabedSurface d + 2 D.
double imageDepth(Image image, double depth, const Waveguide& w);
double scattererDepth(Image image, double imageDepth, const Waveguide& w);

// A leg's energy through its bounces, relative to a direct leg of the same
// length: |R|² per bounce, all at the grazing angle of the line to the
// image (the planes are parallel).
double legEnergy(Image image, double sinGrazing, const Waveguide& w);

// One path's one-way range (half its length) and its energy relative to the
// echo of the image that the receiving pixel sees, as binned with a 20 log r
// gain at that image's range.
struct ImagePath {
    double range = 0.0;
    double weight = 0.0;  // 0: the path does not exist (a scatterer above the surface)
};

// The path out through `out` and back through `back`, of a pixel that sees
// `back`'s image at range r in a direction whose world-up component is `up`
// (the sine of its elevation): range r_c = (r + r_out) / 2, r_out the range
// to the scatterer's `out` image; weight the product of both legs' energies
// and (r_c / r_out)², for the out leg's spreading in place of the back
// leg's, and the gain at r_c in place of that at r.
ImagePath imagePath(Image out, Image back, double range, double up, const Waveguide& w);

}  // namespace sonarsim::acoustics
