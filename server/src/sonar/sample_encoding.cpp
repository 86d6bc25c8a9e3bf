#include "sonar/sample_encoding.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>

#include "acoustics/decibels.hpp"

namespace sonarsim::sonar {

namespace {

// A sample's code, as the mapping defines it.
double codeOf(double e, double dbMin, double scale, double top) {
    return e > 0.0 ? std::clamp(std::round((acoustics::powerRatioToDb(e) - dbMin) * scale), 0.0, top) : 0.0;
}

// U8 codes without a logarithm a sample. Codes only grow with energy, and
// positive floats order as their bit patterns. A table indexed by a float's
// exponent and top mantissa bits gives the code at the start of its bucket
// (a bucket spans 0.07 dB, a code 80/255 dB at the usual range); the
// thresholds (the least float of each code, found by bisection with codeOf)
// then step it up to the sample's own. Kept for the last dB range, which a
// head keeps.
struct U8Table {
    static constexpr int kMantissaBits = 6;
    static constexpr int kShift = 23 - kMantissaBits;
    double dbMin = 0.0, dbMax = 0.0;
    std::array<float, 255> thresholds{};  // [k]: the least positive float whose code is k + 1
    std::vector<std::uint8_t> start;      // per bucket of positive floats, inf's included

    U8Table(double lo, double hi) : dbMin(lo), dbMax(hi), start((0x7F800000u >> kShift) + 1) {
        const double scale = 255.0 / (dbMax - dbMin);
        const auto code = [&](std::uint32_t bits) {
            float e;
            std::memcpy(&e, &bits, sizeof e);
            return codeOf(e, dbMin, scale, 255.0);
        };
        for (int k = 1; k <= 255; ++k) {
            std::uint32_t below = 0, at = 0x7F800000u;  // code(0) = 0 < k ≤ code(+inf) = 255
            while (at - below > 1) {
                const std::uint32_t mid = below + (at - below) / 2;
                (code(mid) >= k ? at : below) = mid;
            }
            std::memcpy(&thresholds[std::size_t(k - 1)], &at, sizeof(float));
        }
        for (std::uint32_t b = 0; b < start.size(); ++b) start[b] = std::uint8_t(code(b << kShift));
    }
    std::uint8_t operator()(float e) const {
        if (!(e > 0.0f)) return 0;  // also NaN
        std::uint32_t bits;
        std::memcpy(&bits, &e, sizeof bits);
        unsigned c = start[bits >> kShift];
        while (c < 255 && e >= thresholds[c]) ++c;
        return std::uint8_t(c);
    }
};

// Fewer samples than this cost less by logarithms than the table costs to build.
constexpr std::size_t kTableFrom = 16384;

}  // namespace

std::string encodeSamples(const std::vector<float>& energy, SampleType type, double dbMin, double dbMax) {
    if (type == SampleType::F32) {
        std::string out(energy.size() * sizeof(float), '\0');
        std::memcpy(out.data(), energy.data(), out.size());
        return out;
    }
    if (type == SampleType::F32Db) {
        std::string out(energy.size() * sizeof(float), '\0');
        for (std::size_t i = 0; i < energy.size(); ++i) {
            const double e = energy[i];
            const float db = float(e > 0.0 ? std::clamp(acoustics::powerRatioToDb(e), dbMin, dbMax) : dbMin);
            std::memcpy(out.data() + i * sizeof(float), &db, sizeof(float));
        }
        return out;
    }
    if (type == SampleType::U8 && energy.size() >= kTableFrom) {
        thread_local std::optional<U8Table> table;
        if (!table || table->dbMin != dbMin || table->dbMax != dbMax) table.emplace(dbMin, dbMax);
        std::string out(energy.size(), '\0');
        for (std::size_t i = 0; i < energy.size(); ++i) out[i] = char((*table)(energy[i]));
        return out;
    }
    const bool wide = type == SampleType::U16;
    const double top = wide ? 65535.0 : 255.0;
    const double scale = top / (dbMax - dbMin);
    std::string out(energy.size() * (wide ? 2 : 1), '\0');
    for (std::size_t i = 0; i < energy.size(); ++i) {
        const auto v = std::uint16_t(codeOf(energy[i], dbMin, scale, top));
        if (wide) {
            out[2 * i] = char(v & 0xFF);
            out[2 * i + 1] = char(v >> 8);
        } else {
            out[i] = char(v);
        }
    }
    return out;
}

}  // namespace sonarsim::sonar
