#include "acoustics/propagation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sonarsim::acoustics {

namespace {
double log10Range(double r) { return std::log10(std::max(r, 1e-3)); }
}  // namespace

Tvg parseTvg(const std::string& text) {
    if (text == "off") return Tvg::Off;
    if (text == "20log") return Tvg::Spreading20;
    if (text == "40log") return Tvg::Spreading40;
    throw std::invalid_argument("expected off, 20log or 40log, got '" + text + "'");
}

const char* tvgName(Tvg tvg) {
    switch (tvg) {
        case Tvg::Off:
            return "off";
        case Tvg::Spreading20:
            return "20log";
        case Tvg::Spreading40:
            return "40log";
    }
    return "?";
}

double twoWayLossDb(double range, double alpha) { return 40.0 * log10Range(range) + 2.0 * alpha * range; }

double tvgDb(Tvg tvg, double range, double alpha) {
    switch (tvg) {
        case Tvg::Off:
            return 0.0;
        case Tvg::Spreading20:
            return 20.0 * log10Range(range) + 2.0 * alpha * range;
        case Tvg::Spreading40:
            return 40.0 * log10Range(range) + 2.0 * alpha * range;
    }
    return 0.0;
}

}  // namespace sonarsim::acoustics
