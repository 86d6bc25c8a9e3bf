// Absorption of sound in sea water: pure functions of the water and the
// frequency. Equations and sources: MODEL.md, "Absorption".
#pragma once

namespace sonarsim::acoustics {

// The water a sonar works in.
struct Water {
    double temperature = 10.0;  // °C
    double salinity = 35.0;     // ppt (PSU)
    double depth = 10.0;        // m below the surface
    double pH = 8.0;
};

// Francois & Garrison (1982), J. Acoust. Soc. Am. 72(3):896 and 72(6):1879:
// boric acid + magnesium sulphate + pure water, in dB/km for `frequency`
// in Hz. Valid 200 Hz – 1 MHz, depth < 5 km (the paper); used beyond 1 MHz
// its pure-water term, which dominates there, grows as f² as measured.
double francoisGarrisonDbPerKm(double frequency, const Water& water);

// Ainslie & McColm (1998), J. Acoust. Soc. Am. 103(3):1671: the simplified
// form of the same three terms, in dB/km. The Cerqueira simulator's implementation uses it
// (docs/cerqueira.md §5); here it is the cross-check of Francois–Garrison.
double ainslieMcColmDbPerKm(double frequency, const Water& water);

// dB of intensity per metre → nepers of amplitude per metre: α_Np = α_dB · ln 10 / 20.
double dbPerMetreToNepersPerMetre(double dbPerMetre);

}  // namespace sonarsim::acoustics
