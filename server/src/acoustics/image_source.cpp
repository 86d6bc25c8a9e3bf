#include "acoustics/image_source.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sonarsim::acoustics {

double surfaceReflection(double frequency, double soundSpeed, double roughness, double sinGrazing) {
    const double k = 2.0 * 3.14159265358979323846 * frequency / soundSpeed;
    const double g = k * roughness * sinGrazing;
    return std::exp(-2.0 * g * g);
}

double rayleighReflection(double densityRatio, double speedRatio, double sinGrazing) {
    const double cos2 = 1.0 - sinGrazing * sinGrazing;
    const double root2 = 1.0 / (speedRatio * speedRatio) - cos2;
    if (root2 <= 0.0) return 1.0;
    const double a = densityRatio * sinGrazing, b = std::sqrt(root2);
    return std::abs((a - b) / (a + b));
}

namespace {
double seabedDepth(const Waveguide& w) {
    if (!w.seabed) throw std::logic_error("a seabed-surface leg needs the seabed");
    return w.seabed->depth;
}
}  // namespace

double imageDepth(Image image, double depth, const Waveguide& w) {
    switch (image) {
        case Image::Direct:
            return depth;
        case Image::Surface:
            return -depth;
        case Image::SeabedSurface:
            return depth + 2.0 * seabedDepth(w);
    }
    return depth;
}

double scattererDepth(Image image, double depthOfImage, const Waveguide& w) {
    switch (image) {
        case Image::Direct:
            return depthOfImage;
        case Image::Surface:
            return -depthOfImage;
        case Image::SeabedSurface:
            return depthOfImage - 2.0 * seabedDepth(w);
    }
    return depthOfImage;
}

double legEnergy(Image image, double sinGrazing, const Waveguide& w) {
    if (image == Image::Direct) return 1.0;
    const double rs = surfaceReflection(w.frequency, w.soundSpeed, w.surfaceRoughness, sinGrazing);
    double e = rs * rs;
    if (image == Image::SeabedSurface) {
        const Seabed& b = *w.seabed;
        const double rb = rayleighReflection(b.densityRatio, b.speedRatio, sinGrazing) *
                          surfaceReflection(w.frequency, w.soundSpeed, b.roughness, sinGrazing);
        e *= rb * rb;
    }
    return e;
}

ImagePath imagePath(Image out, Image back, double range, double up, const Waveguide& w) {
    const double rise = range * up;  // the image's height above the sonar
    const double depth = scattererDepth(back, w.sonarDepth - rise, w);
    if (depth < 0.0) return {};  // above the surface: no path at all
    const double drop = imageDepth(out, depth, w) - w.sonarDepth;
    const double level2 = std::max(0.0, range * range - rise * rise);
    const double outRange = std::sqrt(level2 + drop * drop);
    if (!(outRange > 0.0)) return {};
    const double mean = 0.5 * (range + outRange);
    // The receiving view's echo has spread over its own leg both ways and
    // had the gain at its range: the out leg spreads instead, and the gain
    // is the path's, so (mean / out)² more (MODEL.md, "Multipath").
    const double spreading = (mean / outRange) * (mean / outRange);
    const double weight = legEnergy(back, std::abs(up), w) * legEnergy(out, std::abs(drop) / outRange, w) * spreading;
    return {mean, weight};
}

}  // namespace sonarsim::acoustics
