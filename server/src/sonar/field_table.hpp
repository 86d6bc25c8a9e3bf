// A sonar kind's config fields as one declarative table: each row names its
// YAML key, command-line flag, protobuf SonarConfig field, unit, limits and
// a one-line description, and reaches its value in a SonarSpec. The YAML
// reader, the command line, SetConfig/GetConfig, the checks and the README's
// key table all read these rows (README.md, Sonar config keys).
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "sonar/sonar_spec.hpp"

namespace sonarsim::sonar {

// A value in the unit the config is written in (degrees for a *_deg key):
// a number (counts are whole ones), a seed, or a choice by name.
using FieldValue = std::variant<double, std::uint64_t, std::string>;

struct Interval {
    double lo = 0.0, hi = 0.0;
    bool loOpen = false, hiOpen = false;  // (lo, hi] and so on
    bool contains(double v) const;
    std::string text() const;  // "[1, 2048]", "(0, 120]"
};

struct Field {
    enum class Type { Real, Count, Seed, Choice };
    std::string key;    // YAML key, as in sonars[i].KEY; its flag is flagOf(key)
    std::string proto;  // SonarConfig field (in SI units: rad, m, Hz), or empty: none
    Type type = Type::Real;
    std::string unit;      // of the config's value: deg, m, m/s, Hz, dB, s; empty: none
    double perUnit = 1.0;  // SI value of one unit: the wire's rad per deg
    std::optional<Interval> limits;
    std::vector<std::string> choices;  // a Choice's names; the wire's enum values end in them
    std::string description;
    bool restartsScan = false;  // a change restarts a scanning head's scan
    // The value in the config's unit; empty: unset (automatic).
    std::function<std::optional<FieldValue>(const SonarSpec&)> get;
    // Throws ConfigError("KEY: ...") for a value the field can never hold.
    std::function<void(SonarSpec&, const FieldValue&)> set;
};

// The command-line flag of a key: --KEY, its underscores dashes.
std::string flagOf(const std::string& key);

// "a, b or c": the names an error expects.
std::string oneOf(const std::vector<std::string>& names);

using FieldTable = std::vector<Field>;

// Rows of a member that `ref(spec)` reaches: double, int, std::uint64_t,
// or an optional of the first two (unset: automatic). Reals are stored in
// SI units and shown in `unit` (× 1 / perUnit).
template <typename Ref>
Field numberField(std::string key, std::string proto, std::string unit, double perUnit, std::optional<Interval> limits,
                  std::string description, Ref ref);

// A field a kind holds at one value (an SSS's two beams): it reads as that
// value and refuses any other, with `why`.
Field fixedField(std::string key, std::string proto, int value, std::string why, std::string description);

// A choice among names, read and written by name.
Field choiceField(std::string key, std::string proto, std::vector<std::string> choices, std::string description,
                  std::function<std::string(const SonarSpec&)> get,
                  std::function<void(SonarSpec&, const std::string&)> set);

// The rows every kind has: bins, ranges, sound speed, frequency, gain,
// seed, ping-rate cap, sample type and dB window, all in `spec.fls`.
FieldTable commonFields();

// Each field's own limits, in table order; throws ConfigError("KEY: must be
// within …, got X") for the first value outside them.
void checkLimits(const FieldTable& fields, const SonarSpec& spec);

// The row named `key`, or null.
const Field* findField(const FieldTable& fields, const std::string& key);

// `text` as a value of `field` ("12.5", "42", "sector"); throws
// ConfigError("<at>: ...") when it is not one.
FieldValue parseFieldText(const Field& field, const std::string& text, const std::string& at);

// --- numberField's body.
namespace detail {
template <typename T>
struct Unwrap {
    using type = T;
    static constexpr bool optional = false;
};
template <typename T>
struct Unwrap<std::optional<T>> {
    using type = T;
    static constexpr bool optional = true;
};
[[noreturn]] void notWhole(const std::string& key, double value);
}  // namespace detail

template <typename Ref>
Field numberField(std::string key, std::string proto, std::string unit, double perUnit, std::optional<Interval> limits,
                  std::string description, Ref ref) {
    using Member = std::remove_reference_t<decltype(ref(std::declval<SonarSpec&>()))>;
    using U = detail::Unwrap<Member>;
    using T = typename U::type;
    Field f;
    f.key = std::move(key);
    f.proto = std::move(proto);
    f.type = std::is_same_v<T, std::uint64_t> ? Field::Type::Seed
             : std::is_integral_v<T>          ? Field::Type::Count
                                              : Field::Type::Real;
    f.unit = std::move(unit);
    f.perUnit = perUnit;
    f.limits = limits;
    f.description = std::move(description);
    // The getter reads through the same reference as the setter; it never writes.
    f.get = [ref, perUnit](const SonarSpec& s) -> std::optional<FieldValue> {
        const auto& m = ref(const_cast<SonarSpec&>(s));
        if constexpr (U::optional) {
            if (!m) return std::nullopt;
        }
        const T v = [&] {
            if constexpr (U::optional)
                return *m;
            else
                return m;
        }();
        if constexpr (std::is_same_v<T, std::uint64_t>)
            return FieldValue{v};
        else
            return FieldValue{double(v) / perUnit};
    };
    const std::string k = f.key;
    f.set = [ref, perUnit, k](SonarSpec& s, const FieldValue& value) {
        auto& m = ref(s);
        if constexpr (std::is_same_v<T, std::uint64_t>) {
            m = std::get<std::uint64_t>(value);
        } else {
            const double v = std::get<double>(value);
            if constexpr (std::is_integral_v<T>) {
                if (!(std::abs(v) <= 2147483647.0) || v != std::floor(v)) detail::notWhole(k, v);
                m = T(v);
            } else {
                m = v * perUnit;
            }
        }
    };
    return f;
}

}  // namespace sonarsim::sonar
