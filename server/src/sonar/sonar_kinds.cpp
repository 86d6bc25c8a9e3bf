// The sonar kinds: the one place that lists them. A new kind is its folder
// and one line here.
#include "sonar/fls/fls_kind.hpp"
#include "sonar/mbes/mbes_kind.hpp"
#include "sonar/msis/msis_kind.hpp"
#include "sonar/sonar_kind.hpp"
#include "sonar/sss/sss_kind.hpp"

namespace sonarsim::sonar {

const std::vector<const SonarKind*>& sonarKinds() {
    static const std::vector<const SonarKind*> kinds{&flsKind(), &msisKind(), &sssKind(), &mbesKind()};
    return kinds;
}

}  // namespace sonarsim::sonar
