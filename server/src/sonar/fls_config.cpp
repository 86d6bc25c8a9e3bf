#include "sonar/fls_config.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "acoustics/beam_pattern.hpp"
#include "sonar/fls/fls_kind.hpp"

namespace sonarsim::sonar {

void failField(const std::string& field, const std::string& what, double got) {
    std::ostringstream os;
    os << std::setprecision(10) << field << ": " << what << ", got " << got;
    throw ConfigError(os.str());
}

double FlsConfig::renderedAperture() const {
    if (!acoustics.beamPattern) return apertureVertical;
    const double null = std::asin(std::min(1.0, kPi / acoustics::lineApertureK(apertureVertical)));
    return std::min(2.0 * null, deg2rad(160.0));
}

double FlsConfig::verticalWeight(double elevation) const {
    if (!acoustics.beamPattern) return 1.0;
    const double b = acoustics::linePattern(elevation, acoustics::lineApertureK(apertureVertical));
    return b * b;
}

namespace {
// The seabed's height places the rendered images; its material and roughness only weigh them.
std::optional<double> seabedZ(const acoustics::AcousticConfig& a) {
    return a.seabed ? std::optional<double>(a.seabed->z) : std::nullopt;
}

// What is drawn through the water: the views and the shader's variant with
// multipath, the warp with a profile, whose ranges are at the assumed speed.
bool sameWater(const FlsConfig& a, const FlsConfig& b) {
    const auto& x = a.acoustics;
    const auto& y = b.acoustics;
    const bool sameProfile = x.profile.has_value() == y.profile.has_value() && (!x.profile || *x.profile == *y.profile);
    return x.multipathOrder == y.multipathOrder && x.refraction == y.refraction && sameProfile &&
           x.surfaceZ == y.surfaceZ && seabedZ(x) == seabedZ(y) && x.refractionMaxEdge == y.refractionMaxEdge &&
           (!x.profile || a.soundSpeed == b.soundSpeed);
}
}  // namespace

bool sameGeometry(const FlsConfig& a, const FlsConfig& b) {
    const auto size = [](const std::optional<RenderSize>& r) {
        return r ? std::pair<int, int>{r->width, r->height} : std::pair<int, int>{-1, -1};
    };
    return a.fovHorizontal == b.fovHorizontal && a.apertureVertical == b.apertureVertical && a.beams == b.beams &&
           a.bins == b.bins && a.minRange == b.minRange && a.maxRange == b.maxRange &&
           size(a.renderSize) == size(b.renderSize) && a.views == b.views &&
           a.acoustics.beamPattern == b.acoustics.beamPattern && a.beamWidth() == b.beamWidth() && sameWater(a, b);
}

void validate(const FlsConfig& c) {
    SonarSpec fls;
    fls.fls = c;
    checkLimits(flsKind().fields(), fls);
    checkBeam(c);
}

void checkBeam(const FlsConfig& c) {
    if (c.receiveBeamWidth && !(*c.receiveBeamWidth <= c.fovHorizontal))
        failField("beam_width_deg", "must be at most fov_deg", rad2deg(*c.receiveBeamWidth));
    if (!(c.maxRange > c.minRange)) failField("max_range", "must be greater than min_range", c.maxRange);
    if (!std::isfinite(c.dbMin)) failField("db_min", "must be finite", c.dbMin);
    if (!(c.dbMax > c.dbMin && std::isfinite(c.dbMax))) failField("db_max", "must be finite and above db_min", c.dbMax);
    try {
        acoustics::validate(c.acoustics);
    } catch (const std::invalid_argument& e) {
        throw ConfigError(std::string("acoustics.") + e.what());
    }
    if (c.views) {
        const int fewest = static_cast<int>(std::ceil(c.fovHorizontal / FlsLimits::kWidestView - 1e-9));
        if (*c.views < fewest || *c.views > FlsLimits::kMaxViews)
            failField("views",
                      "must be within [" + std::to_string(fewest) + ", " + std::to_string(FlsLimits::kMaxViews) +
                          "] (at most 120 degrees a view)",
                      *c.views);
    }
    if (c.renderSize) {
        const auto& s = *c.renderSize;
        if (s.width < 1 || s.width > FlsLimits::kMaxRenderSize)
            failField("render_size", "width must be within [1, " + std::to_string(FlsLimits::kMaxRenderSize) + "] px",
                      s.width);
        if (s.height < 1 || s.height > FlsLimits::kMaxRenderSize)
            failField("render_size", "height must be within [1, " + std::to_string(FlsLimits::kMaxRenderSize) + "] px",
                      s.height);
    }
}

SampleType parseSampleType(const std::string& text, const std::string& field) {
    if (text == "f32") return SampleType::F32;
    if (text == "u16") return SampleType::U16;
    if (text == "f32_db") return SampleType::F32Db;
    if (text == "u8") return SampleType::U8;
    throw ConfigError(field + ": expected f32, u16, u8 or f32_db, got '" + text + "'");
}

}  // namespace sonarsim::sonar
