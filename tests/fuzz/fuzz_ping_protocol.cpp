// libFuzzer target: the Ping protocol parser and every Ping360 and Ping1D payload layout (sonarsim::fuzz::pingProtocol
// in targets.hpp).
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    sonarsim::fuzz::pingProtocol({reinterpret_cast<const char*>(data), size});
    return 0;
}
