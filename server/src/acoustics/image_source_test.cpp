// Surface paths by the image-source method, against geometry worked out by
// hand: a sonar 2 m and a scatterer 5 m below the surface, 20 m apart
// horizontally, so the image lies 5 m above the surface.
#include "acoustics/image_source.hpp"

#include <cmath>

#include <gtest/gtest.h>

using namespace sonarsim::acoustics;

namespace {
const double kDirect = std::hypot(20.0, 3.0);  // sonar to scatterer
const double kImage = std::hypot(20.0, 7.0);   // sonar to its image
SurfaceGeometry flat() { return {2.0, 100e3, 1500.0, 0.0}; }
}  // namespace

TEST(SurfaceReflection, IsTheRayleighCoherentCoefficient) {
    // k = 2π · 100 kHz / 1500 m/s = 418.88 m⁻¹; σ = 2.5 mm at 30° grazing:
    // k σ sin θ = 0.52360, |R| = exp(−2 · 0.27416) = 0.57792.
    EXPECT_NEAR(surfaceReflection(100e3, 1500, 0.0025, 0.5), 0.577925, 1e-6);
    EXPECT_DOUBLE_EQ(surfaceReflection(100e3, 1500, 0.0, 0.5), 1.0);     // flat: all of it
    EXPECT_DOUBLE_EQ(surfaceReflection(100e3, 1500, 0.0025, 0.0), 1.0);  // at grazing the roughness is unseen
    EXPECT_LT(surfaceReflection(100e3, 1500, 0.01, 1.0), 1e-15);         // rough at normal incidence: nothing coherent
}

TEST(ImageSource, TheGhostIsAtTheImagesRangeWithTwoBounces) {
    SurfaceGeometry s = flat();
    s.roughness = 0.0025;
    const double up = 7.0 / kImage;  // the image is 7 m above the sonar
    const ImagePath g = ghostFromImage(kImage, up, s);
    EXPECT_NEAR(g.range, kImage, 1e-12);
    const double r = surfaceReflection(100e3, 1500, 0.0025, 7.0 / kImage);
    EXPECT_NEAR(g.weight, std::pow(r, 4), 1e-12);
}

TEST(ImageSource, BothCrossPathsAreAtTheMeanRangeWithOneBounce) {
    SurfaceGeometry s = flat();
    s.roughness = 0.0025;
    const double mean = 0.5 * (kDirect + kImage);
    const double r2 = std::pow(surfaceReflection(100e3, 1500, 0.0025, 7.0 / kImage), 2);
    const ImagePath fromDirect = crossFromDirect(kDirect, -3.0 / kDirect, s);
    const ImagePath fromImage = crossFromImage(kImage, 7.0 / kImage, s);
    EXPECT_NEAR(fromDirect.range, mean, 1e-12);
    EXPECT_NEAR(fromImage.range, mean, 1e-12);
    EXPECT_NEAR(fromDirect.weight, r2, 1e-12);
    EXPECT_NEAR(fromImage.weight, r2, 1e-12);
}

TEST(ImageSource, NothingAboveTheSurfaceHasASurfacePath) {
    // A point 1 m above the surface seen directly (3 m up from the sonar), or
    // an image below the surface, which no real scatterer has.
    EXPECT_EQ(crossFromDirect(std::hypot(10.0, 3.0), 3.0 / std::hypot(10.0, 3.0), flat()).weight, 0.0);
    EXPECT_EQ(ghostFromImage(10.0, 0.1, flat()).weight, 0.0);
    EXPECT_EQ(crossFromImage(10.0, 0.1, flat()).weight, 0.0);
}
