// What every benchmark reports: order statistics and the machine.
#pragma once

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

namespace sonarsim::bench {

struct Summary {
    double median, p95, mean;
};

inline Summary summarise(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    auto rank = [&](double q) { return v[static_cast<size_t>(std::ceil(q * v.size())) - 1]; };
    return {rank(0.5), rank(0.95), std::accumulate(v.begin(), v.end(), 0.0) / v.size()};
}

inline std::string cpuModel() {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);)
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown";
}

}  // namespace sonarsim::bench
