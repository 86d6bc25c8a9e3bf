// NMEA 0183 depth sentences, as an echo sounder sends them: DBT (depth below
// transducer) and DPT (depth, with the transducer's offset). Pure builders.
// Layouts: docs/wire-formats.md §4.3. A sentence is '$', the talker id, the
// type, comma-separated fields, '*', two upper-case hex digits of the XOR of
// every character between '$' and '*', and CR LF.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace sonarsim::heads::nmea0183 {

// The units DBT gives the depth in besides metres: the international foot
// (0.3048 m exactly) and the fathom (6 feet, 1.8288 m).
constexpr double kMetresPerFoot = 0.3048;
constexpr double kMetresPerFathom = 6.0 * kMetresPerFoot;

// Two upper-case letters (SD: sounder, depth; II: integrated instrumentation, ...).
bool isTalker(std::string_view talker);

// "hh": the XOR of the characters of `body` (what lies between '$' and '*').
std::string checksum(std::string_view body);

// "$" body "*" hh CR LF.
std::string sentence(std::string_view body);

// $--DBT,<feet>,f,<metres>,M,<fathoms>,F, each to 0.01. No depth (no bottom
// found): the three numbers empty, as sounders send them.
std::string dbt(std::string_view talker, std::optional<double> depthBelowTransducer);

// $--DPT,<depth below transducer m, 0.01>,<offset m, 0.01>,<maximum range m, 0.1>.
// offset > 0: from the transducer up to the waterline; < 0: down to the keel.
// No depth: the depth field empty, the others as ever.
std::string dpt(std::string_view talker, std::optional<double> depthBelowTransducer, double offset, double maxRange);

}  // namespace sonarsim::heads::nmea0183
