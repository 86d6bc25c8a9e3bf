#include "sonar/first_returns.hpp"

#include <stdexcept>
#include <string>

namespace sonarsim::sonar {

std::vector<BeamReturn> firstReturns(const SonarFrame& frame, const BottomDetectorSettings& settings) {
    const std::size_t bins = frame.bins();
    if (frame.data.size() != frame.beams() * bins)
        throw std::invalid_argument("firstReturns: " + std::to_string(frame.data.size()) + " samples for " +
                                    std::to_string(frame.beams()) + " beams of " + std::to_string(bins) + " bins");
    std::vector<BeamReturn> out(frame.beams());
    for (std::size_t b = 0; b < out.size(); ++b) {
        const float* line = frame.data.data() + b * bins;
        if (const auto echo = detectBottom(line, frame.binRanges.data(), bins, settings))
            out[b] = {float(echo->range), line[echo->bin], float(echo->confidence)};
    }
    return out;
}

}  // namespace sonarsim::sonar
