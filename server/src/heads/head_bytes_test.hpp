// Helpers for the device heads' tests: bytes written out by hand, and all
// of a reaction's messages as they go on the line.
#pragma once

#include <cctype>
#include <string>

#include "heads/device_head.hpp"

namespace sonarsim::test {

// "42 52 | 0e00" → bytes; spaces and bars are for reading.
inline std::string hex(const std::string& text) {
    std::string digits;
    for (const char c : text)
        if (std::isxdigit(static_cast<unsigned char>(c))) digits.push_back(c);
    std::string out;
    for (std::size_t i = 0; i + 1 < digits.size(); i += 2)
        out.push_back(char(std::stoi(digits.substr(i, 2), nullptr, 16)));
    return out;
}

inline std::string bytesOf(const heads::Reaction& r) {
    std::string all;
    for (const auto& m : r.messages) all += m;
    return all;
}

}  // namespace sonarsim::test
