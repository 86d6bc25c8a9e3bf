#include "sonar/bottom_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sonarsim::sonar {

namespace {

// NaN, infinite and negative samples carry no echo.
float clean(float e) { return e > 0.0f && e < INFINITY ? e : 0.0f; }

// The median of the `n` clean samples at `energy`, `zeros` of them 0. Most
// of a beam is empty water, so the zeros are counted rather than sorted.
double median(const float* energy, std::size_t n, std::size_t zeros) {
    if (2 * zeros > n) return 0.0;
    std::vector<double> positive;
    positive.reserve(n - zeros);
    for (std::size_t i = 0; i < n; ++i)
        if (const float v = clean(energy[i]); v > 0.0f) positive.push_back(v);
    // In ascending order the zeros come first: the upper middle value is positive[n / 2 − zeros].
    const auto upper = positive.begin() + std::ptrdiff_t(n / 2 - zeros);
    std::nth_element(positive.begin(), upper, positive.end());
    if (n % 2 == 1) return *upper;
    const double lower = upper == positive.begin() ? 0.0 : *std::max_element(positive.begin(), upper);
    return 0.5 * (*upper + lower);
}

}  // namespace

std::optional<BottomEcho> detectBottom(const std::vector<float>& energy, const std::vector<float>& ranges,
                                       const BottomDetectorSettings& s) {
    if (energy.size() != ranges.size())
        throw std::invalid_argument("detectBottom: " + std::to_string(energy.size()) + " energies for " +
                                    std::to_string(ranges.size()) + " bin ranges");
    return detectBottom(energy.data(), ranges.data(), energy.size(), s);
}

std::optional<BottomEcho> detectBottom(const float* energy, const float* ranges, std::size_t n,
                                       const BottomDetectorSettings& s) {
    if (n == 0) return std::nullopt;
    float peakSample = 0.0f;
    std::size_t zeros = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const float v = clean(energy[i]);
        peakSample = std::max(peakSample, v);
        zeros += v == 0.0f;
    }
    const double peak = peakSample;
    if (!(peak > 0.0)) return std::nullopt;
    const double noise = median(energy, n, zeros);
    const double snrDb = noise > 0.0 ? 10.0 * std::log10(peak / noise) : INFINITY;
    if (snrDb < s.minSnrDb) return std::nullopt;

    const auto e = [energy](std::size_t i) { return double(clean(energy[i])); };
    const double level = s.threshold * peak;
    std::size_t k = 0;
    while (k < n && e(k) < level) ++k;
    if (k == n) return std::nullopt;  // a threshold above 1: no bin reaches it
    std::size_t end = k;
    double echoPeak = 0.0;
    for (; end < n && e(end) >= level; ++end) echoPeak = std::max(echoPeak, e(end));
    double other = 0.0;
    for (std::size_t i = end; i < n; ++i)
        if (e(i) >= level) other = std::max(other, e(i));

    const double spacing = n > 1 ? double(ranges[1]) - double(ranges[0]) : 0.0;
    const double centre = ranges[k];
    const double before = k > 0 ? e(k - 1) : 0.0;
    const double previousCentre = k > 0 ? double(ranges[k - 1]) : centre - spacing;
    double range = previousCentre + (level - before) / (e(k) - before) * (centre - previousCentre);
    if (k == 0) range = std::max(range, centre - spacing / 2.0);

    const double sure = std::clamp((snrDb - s.minSnrDb) / (s.fullSnrDb - s.minSnrDb), 0.0, 1.0);
    const double alone = std::max(0.0, 1.0 - other / echoPeak);
    return BottomEcho{range, sure * alone, k};
}

}  // namespace sonarsim::sonar
