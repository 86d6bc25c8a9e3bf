// The head kinds the daemon emulates: the one place they are registered.
// A new kind is a file beside these, and one line here.
#include "daemon/head_kind.hpp"

namespace sonarsim::daemon {

const HeadKind& ping360Kind();
const HeadKind& ping1dKind();
const HeadKind& oculusKind();
const HeadKind& nmea0183Kind();

const std::vector<const HeadKind*>& headKinds() {
    static const std::vector<const HeadKind*> kinds{&ping360Kind(), &ping1dKind(), &oculusKind(), &nmea0183Kind()};
    return kinds;
}

}  // namespace sonarsim::daemon
