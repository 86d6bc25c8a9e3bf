// libFuzzer target: the native protocol's TCP and COBS framing and the server's envelope decoding
// (sonarsim::fuzz::nativeFraming in targets.hpp).
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    sonarsim::fuzz::nativeFraming({reinterpret_cast<const char*>(data), size});
    return 0;
}
