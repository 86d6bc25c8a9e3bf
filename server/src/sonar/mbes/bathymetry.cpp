#include "sonar/mbes/bathymetry.hpp"

#include <algorithm>
#include <cmath>

namespace sonarsim::sonar {

namespace {

float energyAt(const float* e, std::size_t k) { return std::isfinite(e[k]) && e[k] > 0.0f ? e[k] : 0.0f; }

}  // namespace

std::vector<Sounding> soundings(const SonarFrame& frame, const BottomDetectorSettings& settings) {
    const std::size_t bins = frame.bins();
    std::vector<Sounding> out(frame.beams());
    for (std::size_t b = 0; b < frame.beams(); ++b) {
        const float* e = frame.data.data() + b * bins;
        const auto echo = detectBottom(e, frame.binRanges.data(), bins, settings);
        if (!echo) continue;
        float peak = 0.0f;
        for (std::size_t k = 0; k < bins; ++k) peak = std::max(peak, energyAt(e, k));
        const double level = settings.threshold * peak;
        double sum = 0.0, moment = 0.0, second = 0.0;
        float top = 0.0f;
        std::size_t k = echo->bin;
        for (; k < bins && energyAt(e, k) >= level; ++k) {
            const double w = energyAt(e, k), r = frame.binRanges[k];
            sum += w;
            moment += w * r;
            second += w * r * r;
            top = std::max(top, energyAt(e, k));
        }
        const double range = moment / sum;
        const double spread2 = std::max(0.0, second / sum - range * range);
        const double sigma = std::sqrt(spread2 + frame.binLength * frame.binLength / 12.0);
        const double qf = std::log10(range / sigma);
        const bool cutOff = k == bins;
        const double angle = frame.beamAzimuths[b];
        Sounding& s = out[b];
        s.range = float(range);
        s.depth = float(range * std::cos(angle));
        s.across = float(range * std::sin(angle));
        s.intensity = top;
        s.quality = cutOff ? 0.0f : float(echo->confidence * std::clamp((qf - 1.0) / 1.5, 0.0, 1.0));
    }
    return out;
}

}  // namespace sonarsim::sonar
