// A dotted IPv4 address as its four bytes, for the heads that report where
// they serve (the Ping360's discovery answer, the Oculus status). Pure.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace sonarsim::heads {

// "10.1.200.255" → {10, 1, 200, 255}; nothing unless it is exactly four
// dot-separated decimal numbers 0-255 of 1 to 3 digits.
inline std::optional<std::array<std::uint8_t, 4>> parseIpv4(std::string_view text) {
    std::array<std::uint8_t, 4> out{};
    std::size_t at = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
        std::size_t end = at;
        unsigned value = 0;
        while (end < text.size() && end - at < 3 && text[end] >= '0' && text[end] <= '9')
            value = value * 10 + unsigned(text[end++] - '0');
        const bool last = i + 1 == out.size();
        const bool separated = last ? end == text.size() : end < text.size() && text[end] == '.';
        if (end == at || value > 255 || !separated) return std::nullopt;
        out[i] = std::uint8_t(value);
        at = end + 1;
    }
    return out;
}

}  // namespace sonarsim::heads
