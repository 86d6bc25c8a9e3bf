#include "acoustics/echo_model.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "acoustics/beam_pattern.hpp"
#include "acoustics/decibels.hpp"
#include "acoustics/speckle.hpp"

namespace sonarsim::acoustics {

namespace {

constexpr double kPi = 3.141592653589793;

// ∫₀ˣ of the density of u + v, u uniform on [0, 1], v uniform on [0, w]: the
// share of a bin's energy that a pulse w bins long spreads within x bins of its start.
double spreadShare(double x, double w) {
    x = std::clamp(x, 0.0, 1.0 + w);
    const double i1 = x <= 1.0 ? x * x / 2.0 : x - 0.5;        // ∫ min(1, t)
    const double i2 = x <= w ? 0.0 : (x - w) * (x - w) / 2.0;  // ∫ max(0, t − w)
    return (i1 - i2) / w;
}

}  // namespace

std::vector<double> pulseKernel(double w) {
    if (!(w > 1e-6)) return {1.0};
    const int n = static_cast<int>(std::ceil(1.0 + w));
    std::vector<double> k(static_cast<size_t>(n));
    for (int m = 0; m < n; ++m) k[size_t(m)] = spreadShare(m + 1.0, w) - spreadShare(m, w);
    return k;
}

std::vector<double> beamKernel(double spacing, double beamWidth, double floorDb, int beams) {
    const double k = lineApertureK(beamWidth);
    const double main = meanLinePattern(-spacing / 2.0, spacing / 2.0, k);
    const double floor = dbToPowerRatio(floorDb);
    std::vector<double> out{1.0};
    for (int m = 1; m < beams; ++m) {
        const double nearEdge = m * spacing - spacing / 2.0;
        if (nearEdge >= kPi / 2.0) break;  // a line array's pattern is symmetric about broadside
        const double x = k * std::sin(nearEdge);
        if (x > kPi && 1.0 / (x * x) < floor) break;  // sinc² ≤ 1/x² from here on
        out.push_back(meanLinePattern(nearEdge, nearEdge + spacing, k) / main);
    }
    return out;
}

void convolveRange(std::vector<float>& data, int beams, int bins, const std::vector<double>& kernel, int first,
                   int end) {
    std::vector<double> row(static_cast<size_t>(bins));
    const int n = static_cast<int>(kernel.size());
    for (int b = first; b < (end < 0 ? beams : end); ++b) {
        float* d = data.data() + static_cast<size_t>(b) * bins;
        std::fill(row.begin(), row.end(), 0.0);
        for (int j = 0; j < bins; ++j) {
            if (d[j] == 0.0f) continue;
            const int last = std::min(n, bins - j);
            for (int m = 0; m < last; ++m) row[size_t(j + m)] += kernel[size_t(m)] * d[j];
        }
        for (int j = 0; j < bins; ++j) d[j] = static_cast<float>(row[size_t(j)]);
    }
}

void convolveBeams(const std::vector<float>& in, std::vector<float>& out, int beams, int bins,
                   const std::vector<double>& kernel, int first, int end) {
    const int n = static_cast<int>(kernel.size());
    const std::vector<float> weights(kernel.begin(), kernel.end());
    // Float sums over whole rows of bins, which the compiler vectorises: the
    // kernel's weights fall to the side-lobe floor, far above float's resolution.
    for (int b = first; b < end; ++b) {
        float* acc = out.data() + static_cast<size_t>(b) * bins;
        const float* centre = in.data() + static_cast<size_t>(b) * bins;
        for (int j = 0; j < bins; ++j) acc[j] = weights[0] * centre[j];
        for (int m = 1; m < n; ++m) {
            const float w = weights[size_t(m)];
            const float* below = b - m >= 0 ? in.data() + static_cast<size_t>(b - m) * bins : nullptr;
            const float* above = b + m < beams ? in.data() + static_cast<size_t>(b + m) * bins : nullptr;
            if (below && above)
                for (int j = 0; j < bins; ++j) acc[j] += w * (below[j] + above[j]);
            else if (below || above) {
                const float* s = below ? below : above;
                for (int j = 0; j < bins; ++j) acc[j] += w * s[j];
            }
        }
    }
}

void convolveBeams(std::vector<float>& data, int beams, int bins, const std::vector<double>& kernel) {
    const std::vector<float> in = data;
    convolveBeams(in, data, beams, bins, kernel, 0, beams);
}

double beamSolidAngle(double spacing, double aperture, bool beamPattern) {
    if (!beamPattern) return spacing * 2.0 * std::sin(aperture / 2.0);
    const double k = lineApertureK(aperture);
    const double edge = std::asin(std::min(1.0, kPi / k));  // the first nulls, as the field is rendered
    // Simpson's rule on the smooth b(el)² cos el.
    constexpr int n = 512;
    const double h = 2.0 * edge / n;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i) {
        const double el = -edge + i * h, b = linePattern(el, k);
        sum += (i == 0 || i == n ? 1 : i % 2 ? 4 : 2) * b * b * std::cos(el);
    }
    return spacing * sum * h / 3.0;
}

EchoModel::EchoModel(const AcousticConfig& config, const EchoGeometry& g) : config_(config), geometry_(g) {
    validate(config_);
    alpha_ = config_.absorption ? francoisGarrisonDbPerKm(g.frequency, config_.water) / 1000.0 : 0.0;
    twoK_ = 4.0 * kPi * g.frequency / g.soundSpeed;
    pulse_ = pulseKernel(config_.pulseLength * g.soundSpeed / 2.0 / g.binLength);
    beamLeak_ = config_.beamPattern && g.beams > 1
                    ? beamKernel(g.beamSpacing, g.beamWidth, config_.sideLobeFloorDb, g.beams)
                    : std::vector<double>{1.0};
    noise_ = config_.noiseFloorDb ? dbToPowerRatio(*config_.noiseFloorDb) : 0.0;
    // Scatterers of s_v per m³ and sr in a bin's shell r² Ω Δr return
    // s_v Ω Δr / r² of the source: s_v Ω Δr with the binner's 20 log r.
    reverb_ = config_.volumeScatteringDb
                  ? dbToPowerRatio(*config_.volumeScatteringDb) *
                        beamSolidAngle(g.beamSpacing, g.aperture, config_.beamPattern) * g.binLength
                  : 0.0;
    bool unity = true;
    for (int k = 0; k < g.bins; ++k) {
        const double r = g.minRange + (k + 0.5) * g.binLength;
        // The binner's energy has had 20 log r; the echo itself lost 40 log r + 2αr.
        const double propagationDb = 20.0 * std::log10(std::max(r, 1e-3)) - twoWayLossDb(r, alpha_);
        const double gainDb = tvgDb(config_.tvg, r, alpha_) + g.gainDb;
        propagation_.push_back(static_cast<float>(dbToPowerRatio(propagationDb)));
        gain_.push_back(static_cast<float>(dbToPowerRatio(gainDb)));
        // Exact cancellation is the common case (20log TVG, with or without absorption): test it in dB.
        const double netDb = propagationDb + gainDb;
        combined_.push_back(static_cast<float>(dbToPowerRatio(netDb)));
        if (std::abs(netDb) > 1e-9) unity = false;
    }
    if (unity) combined_.clear();
}

void EchoModel::apply(std::vector<float>& data, const std::vector<float>* speckle, std::uint64_t ping,
                      parallel::WorkerPool* pool) const {
    const int beams = geometry_.beams, bins = geometry_.bins;
    const auto forBeams = [&](const std::function<void(int, int)>& stage) {
        if (!pool) return stage(0, beams);
        pool->forRanges(size_t(beams), [&](size_t first, size_t end) { stage(int(first), int(end)); });
    };
    if (reverb_ > 0.0) {
        // An echo like any other, before the pulse and the side lobes. With
        // speckle its scatterers are drawn afresh each ping (they drift),
        // from their own stream: cell i's is its i-th draw.
        const std::uint64_t key = mixKey(mixKey(geometry_.seed, 0x7265766572ull), ping);
        const bool drawn = config_.speckle;
        forBeams([&](int first, int end) {
            for (int b = first; b < end; ++b) {
                float* d = data.data() + static_cast<size_t>(b) * bins;
                for (int k = 0; k < bins; ++k) {
                    const std::uint64_t i = static_cast<std::uint64_t>(b) * bins + k;
                    d[k] +=
                        static_cast<float>(drawn ? -std::log(uniformOf(key + i * kSplitmixGamma)) * reverb_ : reverb_);
                }
            }
        });
    }
    if (pulse_.size() > 1) forBeams([&](int first, int end) { convolveRange(data, beams, bins, pulse_, first, end); });
    if (beamLeak_.size() > 1) {
        const std::vector<float> in = data;
        forBeams([&](int first, int end) { convolveBeams(in, data, beams, bins, beamLeak_, first, end); });
    }
    const bool speckled = config_.speckle && speckle;
    const float gainNoise =
        config_.gainNoiseDb > 0.0
            ? static_cast<float>(
                  dbToPowerRatio(config_.gainNoiseDb * normalOf(mixKey(mixKey(geometry_.seed, 0x6761696Eull), ping))))
            : 1.0f;
    // Cell i's noise is the i-th draw of the splitmix64 stream seeded by the ping's key.
    const std::uint64_t key = mixKey(mixKey(geometry_.seed, 0x6E6F697365ull), ping);
    if (!speckled && noise_ <= 0.0 && combined_.empty() && gainNoise == 1.0f) return;
    forBeams([&](int first, int end) {
        for (int b = first; b < end; ++b) {
            float* d = data.data() + static_cast<size_t>(b) * bins;
            if (speckled) {
                const float* s = speckle->data() + static_cast<size_t>(b) * bins;
                for (int k = 0; k < bins; ++k) d[k] *= s[k];
            }
            if (noise_ > 0.0) {
                // Noise enters at the receiver, before the TVG, which then lifts it with range.
                for (int k = 0; k < bins; ++k) {
                    const std::uint64_t i = static_cast<std::uint64_t>(b) * bins + k;
                    const double n =
                        -std::log(uniformOf(key + i * kSplitmixGamma)) * noise_;  // exponential: Rayleigh amplitude
                    d[k] = static_cast<float>((d[k] * propagation_[size_t(k)] + n) * gain_[size_t(k)]);
                }
            } else if (!combined_.empty()) {
                for (int k = 0; k < bins; ++k) d[k] *= combined_[size_t(k)];
            }
            if (gainNoise != 1.0f)
                for (int k = 0; k < bins; ++k) d[k] *= gainNoise;
        }
    });
}

}  // namespace sonarsim::acoustics
