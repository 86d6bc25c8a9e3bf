// Paths that bounce once off a flat sea surface, by the image-source method:
// the scene mirrored in the surface plane (MODEL.md, "Multipath"). Pure
// functions of a scatterer's geometry; straight rays.
#pragma once

namespace sonarsim::acoustics {

// The sea surface's coherent reflection coefficient, in magnitude, for a
// ray of grazing angle θ (sin θ given) at frequency f over waves of RMS
// height σ: |R| = exp(−2 (k σ sin θ)²), k = 2π f / c, the Rayleigh
// roughness parameter's Kirchhoff form (Eckart 1953, J. Acoust. Soc. Am.
// 25(3):566). A flat surface (σ = 0) reflects all: |R| = 1, a pressure
// release whose sign no energy sum sees.
double surfaceReflection(double frequency, double soundSpeed, double roughness, double sinGrazing);

// One path's one-way range (half its length) and its energy relative to the
// direct echo's: |R|² per bounce.
struct ImagePath {
    double range = 0.0;
    double weight = 0.0;  // 0: the path does not exist (a scatterer above the surface)
};

struct SurfaceGeometry {
    double sonarDepth = 0.0;  // m below the surface
    double frequency = 0.0;   // Hz
    double soundSpeed = 1500.0;
    double roughness = 0.0;  // m RMS
};

// A scatterer seen directly at range r, its direction's world-up component
// `up` (the sine of its elevation): the cross path, out direct and back by
// the surface, or the reverse, half of length (r + r')/2, r' = |image − sonar|.
ImagePath crossFromDirect(double range, double up, const SurfaceGeometry& s);
// A scatterer's image seen at range r' with world-up component `up`: the
// path surface–scatterer–surface, at r', two bounces.
ImagePath ghostFromImage(double imageRange, double up, const SurfaceGeometry& s);
// The same image's cross path, received from the image's direction.
ImagePath crossFromImage(double imageRange, double up, const SurfaceGeometry& s);

}  // namespace sonarsim::acoustics
