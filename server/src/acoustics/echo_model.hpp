// The acoustic model's stages over a binned frame (beams × bins, beam-major),
// in the order a real echo goes through them. The binner hands over each
// bin's echo energy after a 20 log r gain (Lambert backscatter, spherical
// spreading, no absorption; see backscatter.hpp); the model takes it to the
// output level. Stages that are off cost nothing. Equations: MODEL.md.
#pragma once

#include <cstdint>
#include <vector>

#include "acoustics/acoustic_config.hpp"
#include "parallel/worker_pool.hpp"

namespace sonarsim::acoustics {

// What the model needs to know of the sonar.
struct EchoGeometry {
    int beams = 1;
    int bins = 1;
    double minRange = 0.0;     // m
    double binLength = 1.0;    // m
    double beamSpacing = 0.0;  // rad between beam centres
    double beamWidth = 0.0;    // rad, −3 dB width of each receive beam
    double aperture = 0.0;     // rad, −3 dB vertical width (with the beam pattern off: the hard cut)
    double frequency = 0.0;    // Hz
    double soundSpeed = 1500.0;
    double gainDb = 0.0;  // user gain
    std::uint64_t seed = 0;
};

// Range blur of a pulse `widthBins` = (c τ / 2) / bin length bins long: each
// bin's energy, uniform over the bin, is spread uniformly over the next
// c τ / 2 metres (an echo lasts as long as the pulse). kernel[m] is the
// share that lands m bins further; the shares sum to 1.
std::vector<double> pulseKernel(double widthBins);
// Side-lobe leakage across beams: kernel[m] is the mean of the receive
// pattern (sinc², −3 dB width `beamWidth`) over the beam m spacings off
// axis, relative to its mean over the beam itself (kernel[0] = 1).
// Offsets whose pattern envelope (1/x²) is below `floorDb` are left out.
std::vector<double> beamKernel(double spacing, double beamWidth, double floorDb, int beams);
// data[beam][bin] ← Σ_m kernel[m] · data[beam][bin − m] for beams [first, end); energy past
// the last bin is lost.
void convolveRange(std::vector<float>& data, int beams, int bins, const std::vector<double>& kernel, int first = 0,
                   int end = -1);
// out[beam][bin] ← Σ_m kernel[|m|] · in[beam + m][bin] for beams [first, end); there are no
// beams beyond the fan's edges.
void convolveBeams(const std::vector<float>& in, std::vector<float>& out, int beams, int bins,
                   const std::vector<double>& kernel, int first, int end);
void convolveBeams(std::vector<float>& data, int beams, int bins, const std::vector<double>& kernel);
// The solid angle of one beam, sr: `spacing` of azimuth times the vertical
// aperture's ∫ cos el del, weighted by the two-way pattern b(el)² out to its
// first nulls when `beamPattern` (MODEL.md, "Reverberation").
double beamSolidAngle(double spacing, double aperture, bool beamPattern);

class EchoModel {
public:
    // Throws std::invalid_argument (validate(AcousticConfig)).
    EchoModel(const AcousticConfig& config, const EchoGeometry& geometry);

    // Applies every stage that is on. `speckle` (one factor per cell, from the
    // binner) is used when config.speckle is on; `ping` seeds the per-ping noise.
    // With a pool, each stage's beams are shared between its workers; every
    // cell is computed as it would be alone, so the frame is the same.
    void apply(std::vector<float>& data, const std::vector<float>* speckle, std::uint64_t ping,
               parallel::WorkerPool* pool = nullptr) const;

    const AcousticConfig& config() const { return config_; }
    double alphaDbPerMetre() const { return alpha_; }
    // 2k = 4π f / c, rad per metre of range: the phase an echo's path adds.
    double twoK() const { return twoK_; }
    const std::vector<double>& pulse() const { return pulse_; }
    const std::vector<double>& beamLeak() const { return beamLeak_; }
    double volumeReverberation() const { return reverb_; }

private:
    AcousticConfig config_;
    EchoGeometry geometry_;
    double alpha_ = 0.0;  // dB/m
    double twoK_ = 0.0;
    std::vector<double> pulse_;       // size 1: off
    std::vector<double> beamLeak_;    // size 1: off
    std::vector<float> propagation_;  // per bin: r⁻² · 10^(−2αr/10), relative to the binner's energy
    std::vector<float> gain_;         // per bin: TVG · user gain
    std::vector<float> combined_;     // propagation · gain; empty when all 1
    double noise_ = 0.0;              // mean noise energy per bin; 0 = none
    double reverb_ = 0.0;             // mean volume reverberation per bin, after the 20 log r gain; 0 = none
};

}  // namespace sonarsim::acoustics
