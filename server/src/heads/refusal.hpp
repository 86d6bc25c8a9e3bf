// What a device does not accept. A head throws it while it reads a
// request and answers as that device would: a Ping device with a nack
// naming the problem, an Oculus by ignoring the fire.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace sonarsim::heads {

class Refusal : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

// Throws Refusal("<message>: <field> <value> outside <lo>..<hi>") unless lo ≤ value ≤ hi.
inline void checkRange(const std::string& message, const std::string& field, std::uint64_t value, std::uint64_t lo,
                       std::uint64_t hi) {
    if (value < lo || value > hi)
        throw Refusal(message + ": " + field + " " + std::to_string(value) + " outside " + std::to_string(lo) + ".." +
                      std::to_string(hi));
}

}  // namespace sonarsim::heads
