// Speckle: each scatterer's complex amplitude, frozen in world coordinates.
// Equations: MODEL.md, "Speckle". Inline: the binner draws one per tap.
#pragma once

#include <cmath>
#include <cstdint>

#include "acoustics/fast_math.hpp"

namespace sonarsim::acoustics {

// splitmix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number
// generators", OOPSLA 2014): a bijective 64-bit mixer. splitmix(s + i·γ)
// for i = 0, 1, ... is the splitmix64 generator's stream from seed s.
inline std::uint64_t splitmix(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}
constexpr std::uint64_t kSplitmixGamma = 0x9E3779B97F4A7C15ull;

// Mixes integers into one 64-bit key (splitmix64).
inline std::uint64_t mixKey(std::uint64_t a, std::uint64_t b) { return splitmix(a ^ splitmix(b)); }

// A uniform in (0, 1] from a 64-bit key: 53 bits, shifted so that it is
// never 0 and −ln u is finite.
inline double uniformOf(std::uint64_t key) { return (static_cast<double>(splitmix(key) >> 11) + 1.0) * 0x1.0p-53; }

// A standard normal from a 64-bit key, for the per-ping gain noise.
double normalOf(std::uint64_t key);

// A unit-power circular complex Gaussian, as modulus and phase: the
// scatterer in world cell (ix, iy, iz) for `seed`. From a 64-bit hash of
// the four integers (cellKey), split into two uniforms u1, u2 in
// (0, 1]: modulus √(−ln u1), phase 2π u2 (Box–Muller, in polar form), so
// E|g|² = 1 and |g| is Rayleigh. Pure: the same cell and seed, the same value.
struct Scatterer {
    double modulus;
    double phase;  // rad
};
// The cell's key. The three coordinates are mixed side by side, not one
// after another: two splitmix64 steps deep, not three, and four in all, not six.
inline std::uint64_t cellKey(std::uint64_t seed, std::int64_t ix, std::int64_t iy, std::int64_t iz) {
    const std::uint64_t a = splitmix(std::uint64_t(ix) ^ seed);
    const std::uint64_t b = splitmix(std::uint64_t(iy) + 0x632BE59BD9B4E019ull);
    const std::uint64_t c = splitmix(std::uint64_t(iz) + 0x8CB92BA72F3D8DD7ull);
    return splitmix(a ^ ((b << 21) | (b >> 43)) ^ ((c << 42) | (c >> 22)));
}
// −ln u1 and u2 of the cell: the modulus is √ of the first.
struct ScattererDraw {
    double power;  // |g|²
    double turns;  // the phase, in turns
};
inline ScattererDraw drawScatterer(std::uint64_t seed, std::int64_t ix, std::int64_t iy, std::int64_t iz) {
    const std::uint64_t key = cellKey(seed, ix, iy, iz);
    return {-std::log(uniformOf(key)), uniformOf(key ^ 0xD1B54A32D192ED03ull)};
}
Scatterer scatterer(std::uint64_t seed, std::int64_t ix, std::int64_t iy, std::int64_t iz);

// The scatterer's amplitude times √energy, turned by `extraTurns` more (the
// path's phase 2kr, in turns): the phasor a tap of that energy adds to its cell.
struct Phasor {
    double re, im;
};
inline Phasor scattererPhasor(const ScattererDraw& s, double energy, double extraTurns) {
    const SinCos sc = sinCosTurns(s.turns + extraTurns);
    const double amplitude = std::sqrt(energy * s.power);
    return {amplitude * sc.cos, amplitude * sc.sin};
}

}  // namespace sonarsim::acoustics
