// sin and cos of a phase given in turns, inlined into the binner's loop for
// speckle. A path's phase 2kr is thousands of turns (14,000 at 700 kHz and
// 30 m); reducing it in turns keeps the fraction exact, where sin(2π t) in
// radians has already lost that much of its precision, and one polynomial
// pair costs about half of libm's sin and cos (30 against 50–65 ns on a
// 2 GHz AMD EPYC).
//
// Plain double arithmetic: the same inputs give the same bits on every x86-64
// machine, whatever its libm, as the frames' determinism needs (no FMA
// contraction: the build targets the x86-64 baseline, which has none). The
// error bound is tested against libm in server/src/acoustics/acoustics_test.cpp.
#pragma once

#include <cstdint>
#include <cstring>

namespace sonarsim::acoustics {

struct SinCos {
    double sin, cos;
};

// sin and cos of 2π t, t in turns (any finite value), to an absolute error
// below 1e-15 + |t| · 2^-52 (the reduction to one turn is exact in double only
// for the fraction it keeps). The angle is reduced to an eighth of a turn
// around the nearest quarter, x in [−π/4, π/4], where Taylor series to x^17
// and x^16 leave under 1e-16.
inline SinCos sinCosTurns(double t) {
    const double q = static_cast<double>(static_cast<std::int64_t>(t * 4.0 + (t >= 0.0 ? 0.5 : -0.5)));
    const double x = (t - 0.25 * q) * 6.283185307179586;
    // Taylor series in y = x², by Estrin's scheme: a short dependency chain,
    // where Horner's would keep the binner waiting on it.
    const double y = x * x, y2 = y * y, y4 = y2 * y2, y8 = y4 * y4;
    const double s =
        x * (((1.0 - y * (1.0 / 6)) + y2 * (1.0 / 120 - y * (1.0 / 5040))) +
             y4 * ((1.0 / 362880 - y * (1.0 / 39916800)) + y2 * (1.0 / 6227020800 - y * (1.0 / 1307674368000))) +
             y8 * (1.0 / 355687428096000));
    const double c = ((1.0 - y * 0.5) + y2 * (1.0 / 24 - y * (1.0 / 720))) +
                     y4 * ((1.0 / 40320 - y * (1.0 / 3628800)) + y2 * (1.0 / 479001600 - y * (1.0 / 87178291200))) +
                     y8 * (1.0 / 20922789888000);
    // The quadrant by selecting and negating bits, not by a branch: the
    // quadrant of a random phase is random, and a mispredicted branch cost
    // more than all the arithmetic.
    const std::uint64_t k = static_cast<std::uint64_t>(static_cast<std::int64_t>(q));
    const std::uint64_t swap = 0 - (k & 1), flip = (k & 2) << 62, sign = 1ull << 63;
    std::uint64_t sb, cb;
    std::memcpy(&sb, &s, sizeof sb);
    std::memcpy(&cb, &c, sizeof cb);
    const std::uint64_t sinBits = ((sb & ~swap) | (cb & swap)) ^ flip;
    const std::uint64_t cosBits = ((cb & ~swap) | ((sb ^ sign) & swap)) ^ flip;
    SinCos out;
    std::memcpy(&out.sin, &sinBits, sizeof sinBits);
    std::memcpy(&out.cos, &cosBits, sizeof cosBits);
    return out;
}

}  // namespace sonarsim::acoustics
