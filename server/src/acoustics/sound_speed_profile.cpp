#include "acoustics/sound_speed_profile.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "acoustics/constants.hpp"
#include "acoustics/sound_speed.hpp"

namespace sonarsim::acoustics {

namespace {
[[noreturn]] void refuse(const std::string& where, const std::string& what) {
    throw std::invalid_argument(where + ": " + what);
}
std::string point(const std::string& source, std::size_t i) { return source + " point " + std::to_string(i + 1); }

void check(const std::vector<ProfilePoint>& p, const std::string& source, const std::vector<std::string>& where) {
    if (p.size() < 2) refuse(source, "needs at least two points, got " + std::to_string(p.size()));
    for (std::size_t i = 0; i < p.size(); ++i) {
        const std::string at = where.empty() ? point(source, i) : where[i];
        if (!std::isfinite(p[i].depth) || p[i].depth < 0.0)
            refuse(at, "depth must be a finite number of metres ≥ 0, got " + std::to_string(p[i].depth));
        if (!(p[i].speed >= kMinSoundSpeed && p[i].speed <= kMaxSoundSpeed)) {
            std::ostringstream s;
            s << "speed must be within [" << kMinSoundSpeed << ", " << kMaxSoundSpeed << "] m/s, got " << p[i].speed;
            refuse(at, s.str());
        }
        if (i > 0 && !(p[i].depth > p[i - 1].depth)) {
            std::ostringstream s;
            s << "depths must increase: " << p[i].depth << " m follows " << p[i - 1].depth << " m";
            refuse(at, s.str());
        }
    }
}
}  // namespace

SoundSpeedProfile SoundSpeedProfile::fromPoints(std::vector<ProfilePoint> points, const std::string& source,
                                                const std::vector<std::string>& where) {
    check(points, source, where);
    SoundSpeedProfile p;
    p.points_ = std::move(points);
    return p;
}

SoundSpeedProfile SoundSpeedProfile::fromWater(const std::vector<WaterSample>& samples, const std::string& source,
                                               const std::vector<std::string>& where) {
    std::vector<ProfilePoint> points;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const WaterSample& s = samples[i];
        const std::string at = where.empty() ? point(source, i) : where[i];
        // Mackenzie's fit holds for natural sea water only (MODEL.md, "Sound speed").
        if (!(s.temperature >= -2.0 && s.temperature <= 40.0))
            refuse(at, "temperature must be within [-2, 40] °C, got " + std::to_string(s.temperature));
        if (!(s.salinity >= 0.0 && s.salinity <= 45.0))
            refuse(at, "salinity must be within [0, 45] ppt, got " + std::to_string(s.salinity));
        points.push_back({s.depth, mackenzieSoundSpeed({s.temperature, s.salinity, s.depth, 8.0})});
    }
    return fromPoints(std::move(points), source, where);
}

double SoundSpeedProfile::speedAt(double depth) const {
    if (depth <= points_.front().depth) return points_.front().speed;
    if (depth >= points_.back().depth) return points_.back().speed;
    const auto hi = std::upper_bound(points_.begin(), points_.end(), depth,
                                     [](double d, const ProfilePoint& p) { return d < p.depth; });
    const auto lo = hi - 1;
    return lo->speed + (hi->speed - lo->speed) * (depth - lo->depth) / (hi->depth - lo->depth);
}

bool SoundSpeedProfile::isoSpeed() const {
    return std::all_of(points_.begin(), points_.end(), [&](const auto& p) { return p.speed == points_[0].speed; });
}

double SoundSpeedProfile::minSpeed() const {
    return std::min_element(points_.begin(), points_.end(), [](auto& a, auto& b) { return a.speed < b.speed; })->speed;
}
double SoundSpeedProfile::maxSpeed() const {
    return std::max_element(points_.begin(), points_.end(), [](auto& a, auto& b) { return a.speed < b.speed; })->speed;
}

bool SoundSpeedProfile::operator==(const SoundSpeedProfile& o) const {
    return std::equal(points_.begin(), points_.end(), o.points_.begin(), o.points_.end(),
                      [](const auto& a, const auto& b) { return a.depth == b.depth && a.speed == b.speed; });
}

namespace {

enum class SvpFormat { TwoColumn, Caris, Asvp };

std::string trimmed(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return "";
    return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// "depth speed" with blanks, a comma or a semicolon between; anything after is ignored
// (CARIS and ASVP rows may carry more columns).
bool depthSpeed(std::string line, ProfilePoint& p) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::replace(line.begin(), line.end(), ';', ' ');
    std::istringstream in(line);
    return bool(in >> p.depth >> p.speed);
}

}  // namespace

SoundSpeedProfile readSvpFile(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) throw std::invalid_argument(file.string() + ": cannot read the sound-velocity profile");
    std::vector<ProfilePoint> points;
    std::vector<std::string> where;
    std::optional<SvpFormat> format;
    int carisSections = 0;
    std::string raw;
    for (int n = 1; std::getline(in, raw); ++n) {
        const std::string at = file.string() + ":" + std::to_string(n);
        std::string line = trimmed(raw.substr(0, raw.find('#')));
        if (!format) {
            if (line.empty()) continue;
            if (line.rfind("[SVP_VERSION", 0) == 0) {
                format = SvpFormat::Caris;
                continue;
            }
            if (line.rfind("(", 0) == 0 && line.find("SoundVelocity") != std::string::npos) {
                format = SvpFormat::Asvp;
                continue;
            }
            format = SvpFormat::TwoColumn;
        }
        if (line.empty()) continue;
        if (*format == SvpFormat::Caris) {
            if (line.rfind("Section", 0) == 0) {
                // The first cast only: a file of several is a time series of them.
                if (++carisSections > 1) break;
                continue;
            }
            if (carisSections == 0) continue;  // the file-name line before the first section
        }
        ProfilePoint p;
        if (!depthSpeed(line, p)) refuse(at, "expected 'depth speed' (two numbers), got '" + line + "'");
        points.push_back(p);
        where.push_back(at);
    }
    if (format == SvpFormat::Caris && carisSections == 0) refuse(file.string(), "a CARIS SVP file without a Section");
    return SoundSpeedProfile::fromPoints(std::move(points), file.string(), where);
}

}  // namespace sonarsim::acoustics
