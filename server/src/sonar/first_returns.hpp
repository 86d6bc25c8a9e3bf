// Per beam, the first return: what users of other simulators ask for as
// raw ranges. Each beam's line of bins goes through the bottom detector
// (sonar/bottom_detector.hpp): the first echo that reaches half the beam's
// peak, where that peak stands 10 dB or more above the beam's median. Pure.
#pragma once

#include <vector>

#include "sonar/bottom_detector.hpp"
#include "sonar/sonar_frame.hpp"

namespace sonarsim::sonar {

// One per beam of `frame`, in its order: the range of the first echo (m),
// its energy at the echo's first bin (linear, as frame.data) and the
// detector's confidence; all 0 for a beam with none.
std::vector<BeamReturn> firstReturns(const SonarFrame& frame, const BottomDetectorSettings& settings = {});

}  // namespace sonarsim::sonar
