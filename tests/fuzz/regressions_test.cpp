// The fuzzers' seeds and every crash they found (tests/fuzz/corpus/<target>/,
// tests/fuzz/regressions/<target>/), replayed through the fuzz targets' own
// entry points, built without clang: bad bytes get only the decoder's
// documented refusal, never another exception or a broken invariant.
#include <algorithm>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "targets.hpp"

namespace fs = std::filesystem;

namespace {

struct Target {
    const char* name;
    void (*run)(std::string_view);
};

const Target kTargets[] = {
    {"native_framing", sonarsim::fuzz::nativeFraming},
    {"ping_protocol", sonarsim::fuzz::pingProtocol},
    {"ping360_head", sonarsim::fuzz::ping360Head},
    {"ping1d_head", sonarsim::fuzz::ping1dHead},
    {"oculus", sonarsim::fuzz::oculus},
    {"run_config", sonarsim::fuzz::runConfig},
    {"sdf_world", sonarsim::fuzz::sdfWorld},
};

std::vector<fs::path> inputsOf(const std::string& target) {
    std::vector<fs::path> files;
    for (const char* kind : {"corpus", "regressions"}) {
        const fs::path dir = fs::path(SONARSIM_SOURCE_DIR) / "tests" / "fuzz" / kind / target;
        if (!fs::is_directory(dir)) continue;
        for (const auto& entry : fs::directory_iterator(dir))
            if (entry.is_regular_file()) files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    return files;
}

class FuzzReplay : public ::testing::TestWithParam<Target> {};

TEST_P(FuzzReplay, EverySeedAndCrashDecodesOrIsRefusedCleanly) {
    const auto files = inputsOf(GetParam().name);
    ASSERT_FALSE(files.empty()) << "no seeds for " << GetParam().name << " (tests/fuzz/make_corpus.py writes them)";
    for (const auto& file : files) {
        std::ifstream in(file, std::ios::binary);
        std::stringstream bytes;
        bytes << in.rdbuf();
        try {
            GetParam().run(bytes.str());
        } catch (const std::exception& e) {
            ADD_FAILURE() << file << ": " << e.what();
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Fuzz, FuzzReplay, ::testing::ValuesIn(kTargets),
                         [](const ::testing::TestParamInfo<Target>& p) { return std::string(p.param.name); });

}  // namespace
