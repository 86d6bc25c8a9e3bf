// The sea surface's backscattering strength, for surface reverberation
// (MODEL.md, "Reverberation").
#pragma once

namespace sonarsim::acoustics {

// One knot in m/s (1852 m per hour: the international nautical mile).
constexpr double kMetresPerSecondPerKnot = 1852.0 / 3600.0;

// Chapman & Harris's surface backscattering strength, dB re 1 per m² and
// steradian (Chapman & Harris 1962, J. Acoust. Soc. Am. 34(10):1592):
//   S_s = 3.3 β log10(θ / 30°) − 42.4 log10 β + 2.6,
//   β = 158 (v f^(1/3))^(−0.58),
// θ the grazing angle in degrees, v the wind speed in knots, f in Hz.
// Fitted to measurements at 0.4–6.4 kHz and grazing angles up to about
// 40°; an imaging sonar's use is an extrapolation, which MODEL.md states.
// −∞ at grazing (θ ≤ 0). β depends only on the wind and the frequency, so
// it is worked out once; db() is called per pixel.
class ChapmanHarris {
public:
    ChapmanHarris(double windSpeed, double frequency);
    double db(double grazing) const;

private:
    double beta_, constant_;
};

}  // namespace sonarsim::acoustics
