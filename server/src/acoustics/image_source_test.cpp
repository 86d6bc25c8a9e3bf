// Paths by the image-source method, against geometry worked out by hand: a
// sonar 2 m and a scatterer 5 m below the surface, 20 m apart horizontally,
// so its surface image lies 5 m above the surface; and a seabed 12 m deep.
#include "acoustics/image_source.hpp"

#include <cmath>

#include <gtest/gtest.h>

using namespace sonarsim::acoustics;

namespace {
const double kDirect = std::hypot(20.0, 3.0);  // sonar to scatterer
const double kImage = std::hypot(20.0, 7.0);   // sonar to its surface image
Waveguide flat() { return {2.0, 100e3, 1500.0, 0.0, std::nullopt}; }
// Sand (1900 kg/m³, 1650 m/s) under sea water of 1026.95 kg/m³ and 1500 m/s.
Waveguide withSand() {
    Waveguide w = flat();
    w.seabed = Seabed{12.0, 1900.0 / 1026.95, 1650.0 / 1500.0, 0.0};
    return w;
}
}  // namespace

TEST(SurfaceReflection, IsTheRayleighCoherentCoefficient) {
    // k = 2π · 100 kHz / 1500 m/s = 418.88 m⁻¹; σ = 2.5 mm at 30° grazing:
    // k σ sin θ = 0.52360, |R| = exp(−2 · 0.27416) = 0.57792.
    EXPECT_NEAR(surfaceReflection(100e3, 1500, 0.0025, 0.5), 0.577925, 1e-6);
    EXPECT_DOUBLE_EQ(surfaceReflection(100e3, 1500, 0.0, 0.5), 1.0);     // flat: all of it
    EXPECT_DOUBLE_EQ(surfaceReflection(100e3, 1500, 0.0025, 0.0), 1.0);  // at grazing the roughness is unseen
    EXPECT_LT(surfaceReflection(100e3, 1500, 0.01, 1.0), 1e-15);         // rough at normal incidence: nothing coherent
}

TEST(RayleighReflection, SandAtNormalIncidenceAt45DegreesAndBelowTheCriticalAngle) {
    // m = 1.85014, ν = 1.1. Normal: (mν − 1)/(mν + 1) = 0.341055. At 45°:
    // √(1/1.21 − 0.5) = 0.571355, m sin θ = 1.308245, |R| = 0.392047. The
    // critical grazing angle is acos(1/ν) = 24.62°: below it all is reflected.
    const double m = 1900.0 / 1026.95, nu = 1.1;
    EXPECT_NEAR(rayleighReflection(m, nu, 1.0), 0.341055, 1e-6);
    EXPECT_NEAR(rayleighReflection(m, nu, std::sin(M_PI / 4)), 0.392047, 1e-6);
    EXPECT_DOUBLE_EQ(rayleighReflection(m, nu, std::sin(24.5 * M_PI / 180)), 1.0);
    EXPECT_LT(rayleighReflection(m, nu, std::sin(24.8 * M_PI / 180)), 1.0);
    // Water under water reflects nothing.
    EXPECT_NEAR(rayleighReflection(1.0, 1.0, 0.3), 0.0, 1e-15);
}

TEST(ImageSource, TheGhostIsAtTheImagesRangeWithTwoBounces) {
    Waveguide w = flat();
    w.surfaceRoughness = 0.0025;
    const double up = 7.0 / kImage;  // the image is 7 m above the sonar
    const ImagePath g = imagePath(Image::Surface, Image::Surface, kImage, up, w);
    EXPECT_NEAR(g.range, kImage, 1e-12);
    const double r = surfaceReflection(100e3, 1500, 0.0025, 7.0 / kImage);
    EXPECT_NEAR(g.weight, std::pow(r, 4), 1e-12);
}

TEST(ImageSource, BothCrossPathsAreAtTheMeanRangeWithOneBounce) {
    Waveguide w = flat();
    w.surfaceRoughness = 0.0025;
    const double mean = 0.5 * (kDirect + kImage);
    const double r2 = std::pow(surfaceReflection(100e3, 1500, 0.0025, 7.0 / kImage), 2);
    const ImagePath fromDirect = imagePath(Image::Surface, Image::Direct, kDirect, -3.0 / kDirect, w);
    const ImagePath fromImage = imagePath(Image::Direct, Image::Surface, kImage, 7.0 / kImage, w);
    EXPECT_NEAR(fromDirect.range, mean, 1e-12);
    EXPECT_NEAR(fromImage.range, mean, 1e-12);
    // The path's spreading is 1 / (r² r'²) and its gain r_c²; the view's
    // echo it comes from had 1 / r⁴ and r² of its own range.
    EXPECT_NEAR(fromDirect.weight, r2 * std::pow(mean / kImage, 2), 1e-12);
    EXPECT_NEAR(fromImage.weight, r2 * std::pow(mean / kDirect, 2), 1e-12);
}

TEST(ImageSource, NothingAboveTheSurfaceHasAPath) {
    // A point 1 m above the surface seen directly (3 m up from the sonar), or
    // a surface image below the surface, which no real scatterer has.
    EXPECT_EQ(
        imagePath(Image::Surface, Image::Direct, std::hypot(10.0, 3.0), 3.0 / std::hypot(10.0, 3.0), flat()).weight,
        0.0);
    EXPECT_EQ(imagePath(Image::Surface, Image::Surface, 10.0, 0.1, flat()).weight, 0.0);
    EXPECT_EQ(imagePath(Image::Direct, Image::Surface, 10.0, 0.1, flat()).weight, 0.0);
}

TEST(ImageSource, ASeabedPointSeenAgainAfterARoundTripOfTheWaterColumn) {
    // A seabed point 10 m out, 10 m under the sonar (r_d = 14.142 m). Off the
    // seabed and the surface its image lies 2 · 12 m lower, 34 m under the
    // sonar: r'' = √(10² + 34²) = 35.440 m; the leg meets both planes at
    // sin θ = 34 / r'' = 0.95937, where sand's |R| = 0.345098 and a flat
    // surface's is 1.
    const Waveguide w = withSand();
    const double rd = std::hypot(10.0, 10.0), rb = std::hypot(10.0, 34.0);
    EXPECT_NEAR(imageDepth(Image::SeabedSurface, 12.0, w), 36.0, 1e-12);
    EXPECT_NEAR(scattererDepth(Image::SeabedSurface, 36.0, w), 12.0, 1e-12);
    const double e = std::pow(0.345098, 2), mean = 0.5 * (rd + rb);
    // Out by the bounces, back direct (received from the point itself), and the reverse.
    const ImagePath out = imagePath(Image::SeabedSurface, Image::Direct, rd, -10.0 / rd, w);
    const ImagePath back = imagePath(Image::Direct, Image::SeabedSurface, rb, -34.0 / rb, w);
    EXPECT_NEAR(out.range, mean, 1e-12);
    EXPECT_NEAR(back.range, mean, 1e-12);
    EXPECT_NEAR(out.weight, e * std::pow(mean / rb, 2), 1e-6);
    EXPECT_NEAR(back.weight, e * std::pow(mean / rd, 2), 1e-6);
    // Both legs by the bounces: at r'', four of them, and no change of spreading.
    const ImagePath both = imagePath(Image::SeabedSurface, Image::SeabedSurface, rb, -34.0 / rb, w);
    EXPECT_NEAR(both.range, rb, 1e-12);
    EXPECT_NEAR(both.weight, e * e, 1e-6);
    // Out off the surface (image 12 m above it, 14 m above the sonar), back by the seabed.
    const double rs = std::hypot(10.0, 14.0);
    const ImagePath mixed = imagePath(Image::Surface, Image::SeabedSurface, rb, -34.0 / rb, w);
    EXPECT_NEAR(mixed.range, 0.5 * (rb + rs), 1e-12);
    EXPECT_NEAR(mixed.weight, e * std::pow(0.5 * (rb + rs) / rs, 2), 1e-6);  // the flat surface's leg loses nothing
}
