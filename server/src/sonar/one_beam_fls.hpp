// The one-beam FlsConfig a head of one beam (an MSIS's beam, an SSS's
// channel) renders with, and the way back. Both heads name their bins,
// ranges, sound speed, frequency and ping-rate cap as FlsConfig does; they
// differ only in what they call the beam's two widths, which the member
// pointers `fov` (horizontal) and `aperture` (vertical) name.
#pragma once

#include "sonar/fls_config.hpp"

namespace sonarsim::sonar {

// Hands `each` every field the head shares with its beam, as (head's,
// beam's): one list for both ways, so that they cannot drift apart.
template <typename Head, typename Each>
void forEachBeamField(Head& head, double Head::*fov, double Head::*aperture, FlsConfig& beam, Each each) {
    each(head.*fov, beam.fovHorizontal);
    each(head.*aperture, beam.apertureVertical);
    each(head.bins, beam.bins);
    each(head.minRange, beam.minRange);
    each(head.maxRange, beam.maxRange);
    each(head.soundSpeed, beam.soundSpeed);
    each(head.frequency, beam.frequency);
    each(head.maxPingRate, beam.maxPingRate);
}

// `base` with the head's beam: beams = 1 and the shared fields the head's.
template <typename Head>
FlsConfig oneBeamFls(Head head, double Head::*fov, double Head::*aperture, FlsConfig base) {
    base.beams = 1;
    forEachBeamField(head, fov, aperture, base, [](const auto& from, auto& to) { to = from; });
    return base;
}

// `head` with the fields it shares with its beam taken from `beam`.
template <typename Head>
Head withOneBeamFls(Head head, double Head::*fov, double Head::*aperture, FlsConfig beam) {
    forEachBeamField(head, fov, aperture, beam, [](auto& to, const auto& from) { to = from; });
    return head;
}

}  // namespace sonarsim::sonar
