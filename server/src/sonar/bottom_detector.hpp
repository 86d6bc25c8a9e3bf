// The bottom detector of a single-beam echo sounder: one beam's echo energy
// in, the range of the bottom and a confidence out. Shared by the heads that
// report a depth or altitude (ping1d, nmea0183). Pure.
//
// The rule, as a real sounder's leading-edge tracker:
// 1. Samples that are NaN, infinite or negative carry no echo: they count as 0.
// 2. The noise floor N is the median energy (the water column is most of a
//    beam, so at least half its bins hold no echo), the peak P the largest.
//    No bottom when P is 0 or P < N · 10^(min_snr_db / 10).
// 3. The bottom is the first echo: the first bin k with E_k ≥ threshold · P
//    (the shoalest strong return, not the strongest: a fish or a weak layer
//    below the threshold does not hide it, nor does the multiple at 2h win).
// 4. Its range is where the energy crosses threshold · P, linear between
//    the centres of bins k−1 and k (bin 0: from 0 at one bin spacing before
//    its centre, not below its lower edge). For the step a flat bottom makes
//    with the default threshold (half the step) this is exact when the step
//    falls on a bin edge or a bin centre, and within 0.09 bin between.
// 5. Confidence = s · q, in [0, 1]:
//    s: how far the peak stands above the noise floor, 10 log10(P / N),
//       0 at min_snr_db rising linearly to 1 at full_snr_db (1 for N = 0);
//    q: how far it stands above any other echo: 1 − Q / M, at least 0, with
//       M the peak of the bottom echo (its run of bins ≥ threshold · P) and
//       Q the peak of the strongest later run: two equal echoes are 0.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

namespace sonarsim::sonar {

struct BottomDetectorSettings {
    double threshold = 0.5;   // fraction of the peak's energy (−3 dB) at which an echo begins
    double minSnrDb = 10.0;   // dB the peak must stand above the noise floor
    double fullSnrDb = 30.0;  // dB above the noise floor at which the peak is fully trusted
};

struct BottomEcho {
    double range = 0.0;       // m, along the beam from the transducer
    double confidence = 0.0;  // 0..1
    std::size_t bin = 0;      // the first bin of the echo
};

// `energy[i]` is the echo energy of the bin centred at `ranges[i]` (m,
// increasing, evenly spaced as a frame's are). Throws std::invalid_argument
// when the two differ in size.
std::optional<BottomEcho> detectBottom(const std::vector<float>& energy, const std::vector<float>& ranges,
                                       const BottomDetectorSettings& settings = {});
// The same over `n` samples and bin centres in place (a beam of a frame).
std::optional<BottomEcho> detectBottom(const float* energy, const float* ranges, std::size_t n,
                                       const BottomDetectorSettings& settings = {});

}  // namespace sonarsim::sonar
