// libFuzzer target: the Oculus parser, its message layouts and the head fed any bytes (sonarsim::fuzz::oculus in
// targets.hpp).
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    sonarsim::fuzz::oculus({reinterpret_cast<const char*>(data), size});
    return 0;
}
