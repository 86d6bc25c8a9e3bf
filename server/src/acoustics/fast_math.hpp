// The two transcendental functions the per-tap and per-cell noise needs,
// written out so that they inline into the binner's loop. libm's log and
// sincos are calls the compiler cannot inline or vectorise, and they were
// most of the speckle and noise-floor time (reports/bench/fls.md).
//
// Both are plain double arithmetic: the same inputs give the same bits on
// every x86-64 machine, as the frames' determinism needs (no FMA contraction:
// the build targets the x86-64 baseline, which has none). Error bounds are
// tested against libm in tests/cpp/test_acoustics.cpp.
#pragma once

#include <cstdint>
#include <cstring>

namespace sonarsim::acoustics {

// −ln u for u in (0, 1], to a relative error below 1e-13. u = m · 2^e with m
// in [√½, √2); ln m = 2 atanh z with z = (m − 1) / (m + 1), |z| < 0.172, whose
// odd series to z^15 leaves under 3e-14 (Abramowitz & Stegun 4.1.28).
inline double negLog(double u) {
    std::uint64_t bits;
    std::memcpy(&bits, &u, sizeof bits);
    int e = static_cast<int>((bits >> 52) & 0x7FF) - 1023;
    bits = (bits & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull;  // m in [1, 2)
    double m;
    std::memcpy(&m, &bits, sizeof m);
    if (m > 1.4142135623730951) {
        m *= 0.5;
        ++e;
    }
    const double z = (m - 1.0) / (m + 1.0), y = z * z;
    // Σ y^k / (2k + 1), k = 0 … 7, by Estrin's scheme: a short dependency
    // chain, where Horner's would keep the binner waiting on it.
    const double y2 = y * y, y4 = y2 * y2;
    const double series = ((1.0 + y * (1.0 / 3)) + y2 * (1.0 / 5 + y * (1.0 / 7))) +
                          y4 * ((1.0 / 9 + y * (1.0 / 11)) + y2 * (1.0 / 13 + y * (1.0 / 15)));
    constexpr double kLn2 = 0.6931471805599453;
    return -(e * kLn2 + 2.0 * z * series);
}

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
    // Taylor series in y = x², by Estrin's scheme (see negLog).
    const double y = x * x, y2 = y * y, y4 = y2 * y2, y8 = y4 * y4;
    const double s = x * (((1.0 - y * (1.0 / 6)) + y2 * (1.0 / 120 - y * (1.0 / 5040))) +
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
