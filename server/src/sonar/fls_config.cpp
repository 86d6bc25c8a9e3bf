#include "sonar/fls_config.hpp"

#include <cmath>
#include <sstream>

namespace sonarsim::sonar {

namespace {
[[noreturn]] void fail(const std::string& field, const std::string& what, double got) {
    std::ostringstream os;
    os << field << ": " << what << ", got " << got;
    throw ConfigError(os.str());
}
}  // namespace

void validate(const FlsConfig& c) {
    if (!(c.fovHorizontal >= FlsLimits::kMinFov && c.fovHorizontal <= FlsLimits::kMaxFov))
        fail("fov_deg", "must be within [0.1, 360] degrees", rad2deg(c.fovHorizontal));
    if (!(c.apertureVertical > 0.0 && c.apertureVertical <= FlsLimits::kMaxAperture))
        fail("aperture_deg", "must be within (0, 120] degrees", rad2deg(c.apertureVertical));
    if (c.beams < 1 || c.beams > FlsLimits::kMaxBeams)
        fail("beams", "must be within [1, " + std::to_string(FlsLimits::kMaxBeams) + "]", c.beams);
    if (c.bins < 1 || c.bins > FlsLimits::kMaxBins)
        fail("bins", "must be within [1, " + std::to_string(FlsLimits::kMaxBins) + "]", c.bins);
    if (!(c.minRange >= 0.0 && std::isfinite(c.minRange)))
        fail("min_range", "must be a finite range >= 0 m", c.minRange);
    if (!(c.maxRange > c.minRange && c.maxRange <= FlsLimits::kMaxRange))
        fail("max_range", "must be greater than min_range and at most 1000 m", c.maxRange);
    if (!(c.soundSpeed >= acoustics::kMinSoundSpeed && c.soundSpeed <= acoustics::kMaxSoundSpeed))
        fail("sound_speed", "must be within [1300, 1800] m/s", c.soundSpeed);
    if (c.renderSize) {
        const auto& s = *c.renderSize;
        if (s.width < 1 || s.width > FlsLimits::kMaxRenderSize)
            fail("render_size", "width must be within [1, " + std::to_string(FlsLimits::kMaxRenderSize) + "] px", s.width);
        if (s.height < 1 || s.height > FlsLimits::kMaxRenderSize)
            fail("render_size", "height must be within [1, " + std::to_string(FlsLimits::kMaxRenderSize) + "] px", s.height);
    }
}

}  // namespace sonarsim::sonar
