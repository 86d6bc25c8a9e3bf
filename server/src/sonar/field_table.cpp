#include "sonar/field_table.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <iomanip>
#include <sstream>

namespace sonarsim::sonar {

namespace {

std::string number(double v) {
    std::ostringstream os;
    os << std::setprecision(10) << v;
    return os.str();
}

std::string unitWord(const std::string& unit) { return unit == "deg" ? "degrees" : unit; }

}  // namespace

bool Interval::contains(double v) const { return (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi); }

std::string Interval::text() const {
    return std::string(loOpen ? "(" : "[") + number(lo) + ", " + number(hi) + (hiOpen ? ")" : "]");
}

std::string flagOf(const std::string& key) {
    std::string f = "--" + key;
    std::replace(f.begin(), f.end(), '_', '-');
    return f;
}

std::string oneOf(const std::vector<std::string>& names) {
    std::string text;
    for (std::size_t i = 0; i < names.size(); ++i)
        text += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
    return text;
}

namespace detail {
void notWhole(const std::string& key, double value) {
    throw ConfigError(key + ": expected a whole number, got " + number(value));
}
}  // namespace detail

Field fixedField(std::string key, std::string proto, int value, std::string why, std::string description) {
    Field f;
    f.key = std::move(key);
    f.proto = std::move(proto);
    f.type = Field::Type::Count;
    f.limits = Interval{double(value), double(value)};
    f.description = std::move(description);
    f.get = [value](const SonarSpec&) { return std::optional<FieldValue>(double(value)); };
    f.set = [value, why, k = f.key](SonarSpec&, const FieldValue& v) {
        if (std::get<double>(v) != value) throw ConfigError(k + ": " + why + ", got " + number(std::get<double>(v)));
    };
    return f;
}

Field choiceField(std::string key, std::string proto, std::vector<std::string> choices, std::string description,
                  std::function<std::string(const SonarSpec&)> get,
                  std::function<void(SonarSpec&, const std::string&)> set) {
    Field f;
    f.key = std::move(key);
    f.proto = std::move(proto);
    f.type = Field::Type::Choice;
    f.choices = std::move(choices);
    f.description = std::move(description);
    f.get = [get](const SonarSpec& s) { return std::optional<FieldValue>(get(s)); };
    f.set = [set, k = f.key, names = f.choices](SonarSpec& s, const FieldValue& v) {
        const auto& name = std::get<std::string>(v);
        if (std::find(names.begin(), names.end(), name) == names.end())
            throw ConfigError(k + ": expected " + oneOf(names) + ", got '" + name + "'");
        set(s, name);
    };
    return f;
}

FieldTable commonFields() {
    using L = FlsLimits;
    const auto fls = [](auto member) {
        return [member](SonarSpec & s) -> auto& { return s.fls.*member; };
    };
    return {
        numberField("bins", "bins", "", 1.0, Interval{1, L::kMaxBins}, "range bins of each beam",
                    fls(&FlsConfig::bins)),
        numberField("min_range", "min_range", "m", 1.0, Interval{0, L::kMaxRange}, "start of the first bin",
                    fls(&FlsConfig::minRange)),
        numberField("max_range", "max_range", "m", 1.0, Interval{0, L::kMaxRange, true},
                    "end of the last bin; above min_range", fls(&FlsConfig::maxRange)),
        numberField(
            "sound_speed", "sound_speed", "m/s", 1.0, Interval{acoustics::kMinSoundSpeed, acoustics::kMaxSoundSpeed},
            "sound speed; unset with acoustics.water given: Mackenzie's for that water", fls(&FlsConfig::soundSpeed)),
        numberField("frequency", "frequency", "Hz", 1.0, Interval{L::kMinFrequency, L::kMaxFrequency},
                    "carrier; sets absorption and the beam pattern, reported in frames", fls(&FlsConfig::frequency)),
        numberField("gain_db", "gain_db", "dB", 1.0, Interval{-L::kMaxGainDb, L::kMaxGainDb},
                    "applied to the echo energy", fls(&FlsConfig::gainDb)),
        numberField("seed", "seed", "", 1.0, std::nullopt, "seeds speckle and noise: the same seed, the same bytes",
                    fls(&FlsConfig::seed)),
        numberField("max_ping_rate", "max_ping_rate", "Hz", 1.0, Interval{L::kMinPingRate, L::kMaxPingRate},
                    "cap on the realtime ping rate (below c / 2 max_range)", fls(&FlsConfig::maxPingRate)),
        choiceField(
            "dtype", "dtype", {"f32", "u16", "u8", "f32_db"},
            "sample type on the wire: linear f32, or dB over [db_min, db_max] as u16, u8 or clamped f32",
            [](const SonarSpec& s) {
                switch (s.fls.sampleType) {
                    case SampleType::U16:
                        return std::string("u16");
                    case SampleType::U8:
                        return std::string("u8");
                    case SampleType::F32Db:
                        return std::string("f32_db");
                    case SampleType::F32:
                        break;
                }
                return std::string("f32");
            },
            [](SonarSpec& s, const std::string& v) { s.fls.sampleType = parseSampleType(v, "dtype"); }),
        numberField("db_min", "db_min", "dB", 1.0, std::nullopt, "dB re the source level of u8/u16 code 0",
                    fls(&FlsConfig::dbMin)),
        numberField("db_max", "db_max", "dB", 1.0, std::nullopt, "dB of the top code; above db_min",
                    fls(&FlsConfig::dbMax)),
    };
}

void checkLimits(const FieldTable& fields, const SonarSpec& spec) {
    for (const auto& f : fields) {
        if (!f.limits || f.type == Field::Type::Choice || f.type == Field::Type::Seed) continue;
        const auto v = f.get(spec);
        if (!v) continue;
        const double x = std::get<double>(*v);
        if (!f.limits->contains(x))
            throw ConfigError(f.key + ": must be within " + f.limits->text() +
                              (f.unit.empty() ? "" : " " + unitWord(f.unit)) + ", got " + number(x));
    }
}

const Field* findField(const FieldTable& fields, const std::string& key) {
    const auto it = std::find_if(fields.begin(), fields.end(), [&](const Field& f) { return f.key == key; });
    return it == fields.end() ? nullptr : &*it;
}

FieldValue parseFieldText(const Field& field, const std::string& text, const std::string& at) {
    switch (field.type) {
        case Field::Type::Choice:
            return text;
        case Field::Type::Seed: {
            errno = 0;
            char* end = nullptr;
            const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
            if (text.empty() || *end != '\0' || errno == ERANGE || text[0] == '-')
                throw ConfigError(at + ": expected a whole number in [0, 2^64), got '" + text + "'");
            return std::uint64_t(v);
        }
        case Field::Type::Real:
        case Field::Type::Count:
            break;
    }
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0')
        throw ConfigError(at + ": expected a " + (field.type == Field::Type::Count ? "whole number" : "number") +
                          ", got '" + text + "'");
    return v;
}

}  // namespace sonarsim::sonar
