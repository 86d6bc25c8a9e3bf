// The acoustic model's formulas against published values, and its stages
// against results worked out by hand. MODEL.md (server/src/acoustics) has
// the equations and their sources.
#include <cmath>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "acoustics/absorption.hpp"
#include "acoustics/beam_pattern.hpp"
#include "acoustics/echo_model.hpp"
#include "acoustics/fast_math.hpp"
#include "acoustics/material.hpp"
#include "acoustics/propagation.hpp"
#include "acoustics/sound_speed.hpp"
#include "acoustics/speckle.hpp"
#include "geometry/pose.hpp"

using namespace sonarsim::acoustics;
using sonarsim::deg2rad;
using sonarsim::kPi;

namespace {
Water water(double t, double s, double depth, double pH) { return Water{t, s, depth, pH}; }
}  // namespace

// Check values of the Francois–Garrison equation at the surface, pH 8, as
// tabulated (3 significant figures) with G. Jimenez Arranz's published
// implementation (2017) of Francois & Garrison (1982b): t °C, S ppt, f kHz → dB/km.
TEST(Absorption, FrancoisGarrisonMatchesItsCheckValues) {
    const struct {
        double t, s, fKHz, dbPerKm;
    } checks[] = {{0, 30, 1, 6.10e-2},  {0, 35, 1, 6.40e-2},  {10, 35, 1, 6.00e-2},
                  {0, 30, 10, 1.12},    {0, 35, 10, 1.29},    {10, 35, 10, 9.63e-1},
                  {0, 30, 100, 2.10e1}, {0, 35, 100, 2.34e1}, {10, 35, 100, 3.36e1}};
    for (const auto& c : checks)
        EXPECT_NEAR(francoisGarrisonDbPerKm(c.fKHz * 1e3, water(c.t, c.s, 0, 8)), c.dbPerKm, 0.006 * c.dbPerKm)
            << c.t << " °C, " << c.s << " ppt, " << c.fKHz << " kHz";
}

// The Cerqueira simulator's unit test (docs/cerqueira.md §5): 700 kHz, 20 °C, 35 ppt, pH 8.1, 1 m → 0.0247 Np/m.
TEST(Absorption, AinslieMcColmGivesTheSeedsValue) {
    const double dbPerM = ainslieMcColmDbPerKm(700e3, water(20, 35, 1, 8.1)) / 1000.0;
    EXPECT_NEAR(dbPerMetreToNepersPerMetre(dbPerM), 0.0247, 0.00005);
}

// Ainslie & McColm fitted their formula to Francois–Garrison: within 10 % over the band of imaging sonars.
TEST(Absorption, TheTwoFormulasAgreeOverTheImagingBand) {
    for (const double f : {50e3, 100e3, 300e3, 700e3, 900e3, 1.2e6})
        for (const Water& w : {water(4, 35, 100, 8), water(20, 35, 1, 8.1), water(10, 30, 10, 7.9)}) {
            const double fg = francoisGarrisonDbPerKm(f, w), am = ainslieMcColmDbPerKm(f, w);
            EXPECT_NEAR(am / fg, 1.0, 0.10) << f << " Hz, " << w.temperature << " °C";
        }
}

// Mackenzie (1981)'s own check value.
TEST(SoundSpeed, MackenzieGivesItsCheckValue) {
    EXPECT_NEAR(mackenzieSoundSpeed(water(25, 35, 1000, 8)), 1550.744, 0.0005);
}

TEST(BeamPattern, HalfPowerAtTheBeamwidthNullAndSideLobeWhereTheyBelong) {
    for (const double width : {0.1 * M_PI / 180, 0.5 * M_PI / 180, 2.0 * M_PI / 180, 30.0 * M_PI / 180}) {
        const double k = lineApertureK(width);
        EXPECT_NEAR(linePattern(width / 2, k), 0.5, 1e-12);
        EXPECT_NEAR(linePattern(-width / 2, k), 0.5, 1e-12);
        EXPECT_DOUBLE_EQ(linePattern(0.0, k), 1.0);
        EXPECT_NEAR(linePattern(std::asin(M_PI / k), k), 0.0, 1e-20);  // first null, x = π
        // First side lobe, x = 4.49341: −13.26 dB (sinc² maximum, tan x = x).
        EXPECT_NEAR(10 * std::log10(linePattern(std::asin(4.493409457909064 / k), k)), -13.26, 0.005);
    }
    // The mean over a flat stretch of pattern is the pattern there.
    const double k = lineApertureK(0.05);
    EXPECT_NEAR(meanLinePattern(-1e-6, 1e-6, k), 1.0, 1e-9);
}

TEST(BeamPattern, OneApertureAtTwoFrequencies) {
    // The aperture's length in wavelengths sets the width: L/λ of a 1° beam
    // at 750 kHz is 1.39156 / (π sin 0.5°) = 50.75, at 1.2 MHz 81.20, whose
    // half-power angle is 2 asin(1.39156 / (π · 81.20)) = 0.6250°.
    const double lf = 1.0 * M_PI / 180;
    const double lengthInWavelengths = kHalfPowerArgument / (M_PI * std::sin(lf / 2)) * 1.2e6 / 750e3;
    const double hf = 2 * std::asin(kHalfPowerArgument / (M_PI * lengthInWavelengths));
    EXPECT_NEAR(hf * 180 / M_PI, 0.6250, 5e-5);
    EXPECT_NEAR(beamwidthAtFrequency(lf, 750e3, 1.2e6), hf, 1e-15);
    EXPECT_NEAR(linePattern(hf / 2, lineApertureK(lf) * 1.2e6 / 750e3), 0.5, 1e-12);
    EXPECT_NEAR(beamwidthAtFrequency(beamwidthAtFrequency(lf, 750e3, 1.2e6), 1.2e6, 750e3), lf, 1e-15);
    // Far enough below, the pattern has no half-power point: the whole half-space.
    EXPECT_DOUBLE_EQ(beamwidthAtFrequency(lf, 750e3, 1e3), M_PI);
}

TEST(Propagation, TwoWayLossAndGain) {
    EXPECT_DOUBLE_EQ(twoWayLossDb(1.0, 0.0), 0.0);
    EXPECT_NEAR(twoWayLossDb(10.0, 0.0), 40.0, 1e-12);
    // The same target at 10 m and 40 m: 40 log 4 = 24.08 dB of spreading and 2α · 30 m of absorption.
    EXPECT_NEAR(twoWayLossDb(40.0, 0.1) - twoWayLossDb(10.0, 0.1), 40 * std::log10(4.0) + 6.0, 1e-12);
    EXPECT_NEAR(tvgDb(Tvg::Spreading20, 10.0, 0.1), 20.0 + 2.0, 1e-12);
    EXPECT_NEAR(tvgDb(Tvg::Spreading40, 10.0, 0.1), 40.0 + 2.0, 1e-12);
    EXPECT_DOUBLE_EQ(tvgDb(Tvg::Off, 10.0, 0.1), 0.0);
    EXPECT_EQ(parseTvg("40log"), Tvg::Spreading40);
    EXPECT_THROW(parseTvg("30log"), std::invalid_argument);
}

// A bin's energy spread over a pulse two bins long: the convolution of two
// boxes (1 and 2 bins) integrated over each bin is ¼, ½, ¼.
TEST(EchoStages, PulseKernelIsTheTrapezoidOfBinAndPulse) {
    const auto two = pulseKernel(2.0);
    ASSERT_EQ(two.size(), 3u);
    EXPECT_NEAR(two[0], 0.25, 1e-12);
    EXPECT_NEAR(two[1], 0.5, 1e-12);
    EXPECT_NEAR(two[2], 0.25, 1e-12);
    EXPECT_EQ(pulseKernel(0.0), std::vector<double>{1.0});
    for (const double w : {0.3, 1.0, 2.7, 40.0}) {
        const auto k = pulseKernel(w);
        EXPECT_NEAR(std::accumulate(k.begin(), k.end(), 0.0), 1.0, 1e-12) << w;
        EXPECT_EQ(k.size(), size_t(std::ceil(1.0 + w))) << w;
    }
    // Half a bin: ¾ stays, ¼ moves one bin on (∫ of the trapezoid of 1 and ½).
    const auto half = pulseKernel(0.5);
    EXPECT_NEAR(half[0], 0.75, 1e-12);
    EXPECT_NEAR(half[1], 0.25, 1e-12);
}

TEST(EchoStages, RangeConvolutionKeepsEnergyInsideTheWindow) {
    std::vector<float> data{0, 4, 0, 0, 0, /* beam 1 */ 0, 0, 0, 0, 8};
    convolveRange(data, 2, 5, pulseKernel(2.0));
    EXPECT_EQ(data, (std::vector<float>{0, 1, 2, 1, 0, 0, 0, 0, 0, 2}));  // beam 1 loses what passes its last bin
}

TEST(EchoStages, BeamKernelIsTheSideLobeLevelOfEachNeighbour) {
    const double spacing = 0.5 * M_PI / 180;
    const auto k = beamKernel(spacing, spacing, -40.0, 256);
    ASSERT_GT(k.size(), 3u);
    EXPECT_DOUBLE_EQ(k[0], 1.0);
    // Neighbour m: the mean of sinc² over [m s − s/2, m s + s/2], by a finer rule than the kernel's.
    const double kk = lineApertureK(spacing);
    const double main = meanLinePattern(-spacing / 2, spacing / 2, kk, 2000);
    for (size_t m = 1; m < k.size(); ++m)
        EXPECT_NEAR(k[m], meanLinePattern((m - 0.5) * spacing, (m + 0.5) * spacing, kk, 2000) / main, 1e-6) << m;
    // Far enough out, the envelope 1/x² is below −40 dB and the kernel ends.
    const double x = kk * std::sin((k.size() - 0.5) * spacing);
    EXPECT_LT(1 / (x * x), 1e-4);
    std::vector<float> data(5 * 2, 0.0f);
    data[2 * 2 + 1] = 1.0f;  // beam 2, bin 1
    convolveBeams(data, 5, 2, k);
    EXPECT_FLOAT_EQ(data[2 * 2 + 1], 1.0f);
    EXPECT_FLOAT_EQ(data[1 * 2 + 1], float(k[1]));
    EXPECT_FLOAT_EQ(data[4 * 2 + 1], float(k[2]));
    EXPECT_FLOAT_EQ(data[1 * 2 + 0], 0.0f);
}

TEST(Speckle, ScatterersAreUnitPowerRayleighAndFrozen) {
    const Scatterer a = scatterer(7, 1, -2, 3);
    const Scatterer b = scatterer(7, 1, -2, 3);
    EXPECT_EQ(a.modulus, b.modulus);
    EXPECT_EQ(a.phase, b.phase);
    EXPECT_NE(scatterer(8, 1, -2, 3).modulus, a.modulus);
    double power = 0, modulus = 0, re = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        const Scatterer s = scatterer(1, i, i % 7, -i);
        power += s.modulus * s.modulus;
        modulus += s.modulus;
        re += s.modulus * std::cos(s.phase);
    }
    // E|g|² = 1; Rayleigh with E|g|² = 1 has E|g| = √π / 2; the phase is uniform, so E Re g = 0.
    EXPECT_NEAR(power / n, 1.0, 0.01);
    EXPECT_NEAR(modulus / n, std::sqrt(M_PI) / 2, 0.005);
    EXPECT_NEAR(re / n, 0.0, 0.01);
}

TEST(EchoModel, DefaultsCancelExactlyAndTermsApplyPerBin) {
    EchoGeometry g;
    g.beams = 1;
    g.bins = 3;
    g.minRange = 9.0;
    g.binLength = 1.0;  // bin centres 9.5, 10.5, 11.5 m
    g.frequency = 350e3;
    AcousticConfig c;  // absorption on, 20log TVG: the loss is undone exactly
    std::vector<float> data{1, 2, 3};
    EchoModel(c, g).apply(data, nullptr, 0);
    EXPECT_EQ(data, (std::vector<float>{1, 2, 3}));
    c.tvg = Tvg::Off;
    const EchoModel off(c, g);
    data = {1, 1, 1};
    off.apply(data, nullptr, 0);
    // Off: the echo keeps its 40 log r + 2αr loss; the binner's energy had 20 log r.
    const double alpha = francoisGarrisonDbPerKm(350e3, c.water) / 1000.0;
    EXPECT_DOUBLE_EQ(off.alphaDbPerMetre(), alpha);
    for (int k = 0; k < 3; ++k) {
        const double r = 9.5 + k;
        EXPECT_NEAR(10 * std::log10(data[size_t(k)]), 20 * std::log10(r) - twoWayLossDb(r, alpha), 1e-4) << k;
    }
    c.absorption = false;
    c.tvg = Tvg::Spreading40;
    g.gainDb = 3.0;
    data = {1, 1, 1};
    EchoModel(c, g).apply(data, nullptr, 0);
    EXPECT_NEAR(10 * std::log10(data[0]), 20 * std::log10(9.5) + 3.0, 1e-4);  // 40 log r − 40 log r + 20 log r
}

TEST(EchoModel, NoiseIsSeededByPingAndRefusesBadValues) {
    EchoGeometry g;
    g.beams = 4;
    g.bins = 500;
    g.frequency = 350e3;
    AcousticConfig c;
    c.tvg = Tvg::Off;
    c.absorption = false;
    c.noiseFloorDb = -60.0;
    const EchoModel model(c, g);
    std::vector<float> a(2000, 0.0f), b(2000, 0.0f), later(2000, 0.0f);
    model.apply(a, nullptr, 5);
    model.apply(b, nullptr, 5);
    model.apply(later, nullptr, 6);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, later);
    // Exponential energy with mean 10^−6, before a TVG that is off.
    EXPECT_NEAR(std::accumulate(a.begin(), a.end(), 0.0) / a.size(), 1e-6, 0.1e-6);
    c.pulseLength = -1;
    EXPECT_THROW(EchoModel(c, g), std::invalid_argument);
    c.pulseLength = 0;
    c.water.temperature = NAN;
    try {
        validate(c);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "water.temperature: must be within [-2, 40] °C, got nan");
    }
}

TEST(Reverberation, ABeamsSolidAngleIsItsAzimuthTimesItsElevationsCosineIntegral) {
    // Hard cut: Δφ (sin e₁ − sin e₀) for the region of azimuth width Δφ and elevations e₀..e₁.
    EXPECT_NEAR(beamSolidAngle(0.01, deg2rad(20), false), 0.01 * 2 * std::sin(deg2rad(10)), 1e-15);
    // With the two-way pattern, by the trapezoid rule on 20 000 steps, out to the first nulls.
    const double k = lineApertureK(deg2rad(20)), edge = std::asin(kPi / k);
    double trapezoid = 0;
    const int n = 20000;
    for (int i = 0; i <= n; ++i) {
        const double el = -edge + 2 * edge * i / n, b = linePattern(el, k);
        trapezoid += (i == 0 || i == n ? 0.5 : 1.0) * b * b * std::cos(el);
    }
    trapezoid *= 2 * edge / n;
    EXPECT_NEAR(beamSolidAngle(0.01, deg2rad(20), true), 0.01 * trapezoid, 1e-9);
    // Narrower than the hard cut: the pattern's square falls off inside the −3 dB width.
    EXPECT_LT(beamSolidAngle(0.01, deg2rad(20), true), beamSolidAngle(0.01, deg2rad(20), false));
}

TEST(Reverberation, TheVolumeGivesSvOmegaDeltaRPerBinAndSpecklesItPerPing) {
    EchoGeometry g;
    g.beams = 8;
    g.bins = 2000;
    g.binLength = 0.02;
    g.beamSpacing = deg2rad(0.5);
    g.aperture = deg2rad(20);
    g.frequency = 350e3;
    AcousticConfig c;
    c.volumeScatteringDb = -70.0;
    const double expected = 1e-7 * g.beamSpacing * 2 * std::sin(deg2rad(10)) * 0.02;
    const EchoModel plain(c, g);
    EXPECT_NEAR(plain.volumeReverberation(), expected, 1e-12 * expected);
    std::vector<float> flat(16000, 0.0f);
    plain.apply(flat, nullptr, 0);
    for (float v : flat) ASSERT_NEAR(v, expected, 1e-6 * expected);
    c.speckle = true;
    const EchoModel speckled(c, g);
    std::vector<float> a(16000, 0.0f), b(16000, 0.0f), next(16000, 0.0f);
    speckled.apply(a, nullptr, 3);
    speckled.apply(b, nullptr, 3);
    speckled.apply(next, nullptr, 4);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, next);
    // Exponential with the same mean: 16 000 draws put it within 1.6 % (2σ).
    EXPECT_NEAR(std::accumulate(a.begin(), a.end(), 0.0) / a.size(), expected, 0.016 * expected);
}

TEST(Materials, ReflectionCoefficientsAndTheFacetTerm) {
    EXPECT_DOUBLE_EQ(reflectionCoefficient(1.0, 1.0), 0.0);
    EXPECT_DOUBLE_EQ(reflectionCoefficient(1.0, 3.0), 0.5);
    EXPECT_DOUBLE_EQ(reflectionCoefficient(3.0, 1.0), -0.5);  // a softer medium inverts the wave
    // Steel (7850 kg/m³ × 5960 m/s) in sea water (1026.95 kg/m³ × 1500 m/s), worked by hand: R = 0.93625.
    EXPECT_NEAR(reflectionCoefficient(seawaterImpedance(1500.0), 7850.0 * 5960.0), 0.93625, 5e-6);
    // Kirchhoff facets: R² / (8π δ²) at normal incidence; where tan²ψ = 2δ², e^−1 of it over cos⁴ψ.
    const double r = 0.5, d = 0.1;
    EXPECT_NEAR(facetBackscatter(r, d, 1.0), r * r / (8 * M_PI * d * d), 1e-12);
    const double cos = 1.0 / std::sqrt(1.0 + 2 * d * d);
    EXPECT_NEAR(facetBackscatter(r, d, cos), r * r / (8 * M_PI * d * d) * std::exp(-1.0) / std::pow(cos, 4), 1e-12);
    EXPECT_EQ(facetBackscatter(r, 0.0, 1.0), 0.0);
}

TEST(Materials, SurfaceLawsAreLambertOrImpedanceAndNameBadFields) {
    const double zw = seawaterImpedance(1500.0);
    // Sand: Lambert with Mackenzie's μ = −27 dB: the patch returns μ cos ψ dΩ.
    const SurfaceLaw sand(builtinMaterials()[0], zw);
    EXPECT_EQ(builtinMaterials()[0].name, "sand");
    EXPECT_NEAR(10 * std::log10(sand.lambertMu()), -27.0, 1e-12);
    EXPECT_NEAR(sand.patchEnergy(0.5, 2e-3), sand.lambertMu() * 0.5 * 2e-3, 1e-18);
    // Steel: no μ of its own, so R² (HoloOcean's rule).
    const Material steel{"steel", std::nullopt, 7850.0, 5960.0, 0.0};
    const SurfaceLaw s(steel, zw);
    EXPECT_NEAR(s.lambertMu(), 0.93625 * 0.93625, 1e-5);
    // Roughness adds the facet term, σ_K dΩ / cos ψ.
    const SurfaceLaw rough(Material{"r", 0.01, 7850.0, 5960.0, 0.1}, zw);
    EXPECT_NEAR(rough.patchEnergy(1.0, 1e-3), (0.01 + facetBackscatter(rough.reflection(), 0.1, 1.0)) * 1e-3, 1e-15);
    const auto error = [](const Material& m) {
        try {
            validate(m);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(error(Material{"x", 2.0, std::nullopt, std::nullopt, 0.0}), "x.lambert_mu: must be within [0, 1], got 2");
    EXPECT_EQ(error(Material{"x", std::nullopt, 1000.0, std::nullopt, 0.0}),
              "x: density and sound_speed go together (the impedance ρc)");
    EXPECT_EQ(error(Material{"x", std::nullopt, std::nullopt, std::nullopt, 0.0}),
              "x: needs lambert_mu, or density and sound_speed");
    for (const auto& m : builtinMaterials()) EXPECT_EQ(error(m), "") << m.name;
}

// The inlined sin and cos against libm.
TEST(FastMath, SinCosOfTurnsMatchesLibmInEveryQuadrant) {
    for (double t = -3.0; t <= 3.0; t += 0.001) {
        const SinCos sc = sinCosTurns(t);
        EXPECT_NEAR(sc.sin, std::sin(2 * M_PI * t), 1e-14) << t;
        EXPECT_NEAR(sc.cos, std::cos(2 * M_PI * t), 1e-14) << t;
    }
    // Far from 0 the reduction keeps the fraction of a turn: 14,000 turns is 30 m at 700 kHz.
    const SinCos far = sinCosTurns(14000.125);
    EXPECT_NEAR(far.sin, std::sqrt(0.5), 1e-11);
    EXPECT_NEAR(far.cos, std::sqrt(0.5), 1e-11);
    EXPECT_EQ(sinCosTurns(0.25).sin, 1.0);
    EXPECT_EQ(sinCosTurns(0.5).cos, -1.0);
}
