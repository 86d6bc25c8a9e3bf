#include "acoustics/image_source.hpp"

#include <algorithm>
#include <cmath>

namespace sonarsim::acoustics {

double surfaceReflection(double frequency, double soundSpeed, double roughness, double sinGrazing) {
    const double k = 2.0 * 3.14159265358979323846 * frequency / soundSpeed;
    const double g = k * roughness * sinGrazing;
    return std::exp(-2.0 * g * g);
}

namespace {
// With the sonar d_s and the scatterer d_p below the surface, the image
// lies d_p above it: r'² − r² = (d_p + d_s)² − (d_p − d_s)² = 4 d_p d_s.
// The reflected leg meets the surface at the grazing angle of the line
// from the sonar to the image: sin θ = (d_p + d_s) / r'.
double energyPerBounce(const SurfaceGeometry& s, double sinGrazing) {
    const double r = surfaceReflection(s.frequency, s.soundSpeed, s.roughness, sinGrazing);
    return r * r;
}
}  // namespace

ImagePath crossFromDirect(double range, double up, const SurfaceGeometry& s) {
    const double dp = s.sonarDepth - range * up;
    if (dp < 0.0) return {};
    const double image = std::sqrt(range * range + 4.0 * dp * s.sonarDepth);
    return {0.5 * (range + image), energyPerBounce(s, (dp + s.sonarDepth) / image)};
}

ImagePath ghostFromImage(double imageRange, double up, const SurfaceGeometry& s) {
    const double dp = imageRange * up - s.sonarDepth;
    if (dp < 0.0) return {};
    const double e = energyPerBounce(s, up);
    return {imageRange, e * e};
}

ImagePath crossFromImage(double imageRange, double up, const SurfaceGeometry& s) {
    const double dp = imageRange * up - s.sonarDepth;
    if (dp < 0.0) return {};
    const double direct = std::sqrt(std::max(0.0, imageRange * imageRange - 4.0 * dp * s.sonarDepth));
    return {0.5 * (direct + imageRange), energyPerBounce(s, up)};
}

}  // namespace sonarsim::acoustics
