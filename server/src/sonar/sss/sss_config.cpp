#include "sonar/sss/sss_config.hpp"

#include <stdexcept>

#include "sonar/msis/scan_schedule.hpp"
#include "sonar/one_beam_fls.hpp"
#include "sonar/sss/sss_kind.hpp"

namespace sonarsim::sonar {

void validate(const SssConfig& c) { validate(sssSpec(c)); }

double channelAzimuth(SssChannel channel) { return channel == SssChannel::Port ? -kPi / 2.0 : kPi / 2.0; }

FlsConfig channelConfig(const SssConfig& c, FlsConfig f) {
    return oneBeamFls(c, &SssConfig::horizontalBeamwidth, &SssConfig::verticalBeamwidth, f);
}

SssConfig withChannel(SssConfig c, const FlsConfig& f) {
    return withOneBeamFls(c, &SssConfig::horizontalBeamwidth, &SssConfig::verticalBeamwidth, f);
}

Pose channelPose(const Pose& sonarPose, const SssConfig& c, SssChannel channel) {
    return headPose(sonarPose, channelAzimuth(channel)) * Pose(0, 0, 0, 0, c.tilt, 0);
}

SonarFrame sideScanPing(const SssConfig& c, const Pose& sonarPose,
                        const std::function<SonarFrame(const Pose&)>& renderChannel) {
    SonarFrame port = renderChannel(channelPose(sonarPose, c, SssChannel::Port));
    const SonarFrame starboard = renderChannel(channelPose(sonarPose, c, SssChannel::Starboard));
    if (port.beams() != 1 || starboard.beams() != 1 || port.bins() != starboard.bins())
        throw std::logic_error("a side-scan channel renders one beam, both of the same bins");
    // The channel's one beam is centred on its own axis (azimuth 0); abeam on the sonar.
    port.beamAzimuths = {port.beamAzimuths[0] + float(channelAzimuth(SssChannel::Port)),
                         starboard.beamAzimuths[0] + float(channelAzimuth(SssChannel::Starboard))};
    port.data.insert(port.data.end(), starboard.data.begin(), starboard.data.end());
    port.sonarPose = sonarPose;
    port.beamElevation = -float(c.tilt);
    return port;
}

}  // namespace sonarsim::sonar
