#include "sonar/mbes/mbes_kind.hpp"

#include <sstream>

#include "sonar/mbes/mbes_model.hpp"

namespace sonarsim::sonar {

namespace {

// Generic defaults, not a particular head's: 256 beams over 130° across
// the track, 1° along it, 1000 bins over 100 m at 400 kHz.
SonarSpec mbesDefaults() {
    SonarSpec s;
    s.name = "mbes";
    s.kind = &mbesKind();
    s.fls.fovHorizontal = deg2rad(130.0);
    s.fls.apertureVertical = deg2rad(1.0);
    s.fls.beams = 256;
    s.fls.bins = 1000;
    s.fls.minRange = 0.0;
    s.fls.maxRange = 100.0;
    s.fls.frequency = 400e3;
    return s;
}

// R2Sonic Sonic 2024. Sources:
// [O] Sonic 2024/2022 Operation Manual V5.0 (R2Sonic, 2014), §1.1: "a user
//     selectable frequency range of 200 kHz to 400 kHz"; "a user selectable
//     opening angle, from 10° to 160°, using all 256 beams".
// [D] R2Sonic's Sonic 2024 datasheet: 0.5° across-track × 1° along-track
//     beams at 400 kHz; up to 60 pings a second. These are NOT in [O] as
//     read, nor in any reference of this project; check them against the
//     datasheet before relying on them.
// 400 kHz [O], 256 beams over 160° [O] (narrow it with swath_deg), 0.5° × 1° beams [D], 60 Hz [D].
void r2sonic2024(SonarSpec& s) {
    s.fls.frequency = 400e3;
    s.fls.beams = 256;
    s.fls.fovHorizontal = deg2rad(160.0);
    s.fls.receiveBeamWidth = deg2rad(0.5);
    s.fls.apertureVertical = deg2rad(1.0);
    s.fls.maxPingRate = 60.0;
    s.fls.acoustics.beamPattern = true;
}

class MbesKind final : public SonarKind {
public:
    std::string type() const override { return "mbes"; }
    std::string summary() const override {
        return "multibeam echo sounder: a fan across-track centred on nadir, with a sounding per beam";
    }
    SonarSpec defaults() const override { return mbesDefaults(); }

    const FieldTable& fields() const override {
        static const FieldTable table = [] {
            using L = FlsLimits;
            const double deg = deg2rad(1.0);
            FieldTable t{
                numberField(
                    "swath_deg", "fov", "deg", deg, Interval{rad2deg(L::kMinFov), 180},
                    "across-track opening of the fan, centred on nadir",
                    [](SonarSpec & s) -> auto& { return s.fls.fovHorizontal; }),
                numberField(
                    "along_track_deg", "aperture", "deg", deg, Interval{0, rad2deg(L::kMaxAperture), true},
                    "-3 dB width of the fan along-track",
                    [](SonarSpec & s) -> auto& { return s.fls.apertureVertical; }),
                numberField(
                    "beams", "beams", "", 1.0, Interval{1, L::kMaxBeams}, "beams across the swath",
                    [](SonarSpec & s) -> auto& { return s.fls.beams; }),
                numberField(
                    "beam_width_deg", "", "deg", deg, Interval{rad2deg(L::kMinBeamWidth), rad2deg(L::kMaxBeamWidth)},
                    "-3 dB across-track width of each beam; unset: the beam spacing",
                    [](SonarSpec & s) -> auto& { return s.fls.receiveBeamWidth; }),
            };
            for (auto& f : commonFields()) t.push_back(std::move(f));
            return t;
        }();
        return table;
    }

    void check(const SonarSpec&) const override {}
    std::vector<Preset> presets() const override { return {{"r2sonic_2024", r2sonic2024}}; }

    std::string describe(const SonarSpec& s) const override {
        std::ostringstream os;
        os << "MBES, " << s.fls.beams << " beams over " << rad2deg(s.fls.fovHorizontal) << " deg x " << s.fls.bins
           << " bins";
        return os.str();
    }

    std::unique_ptr<SonarModel> makeModel(const SonarSpec& spec, const RenderResources& resources) const override {
        return std::make_unique<MbesModel>(spec, resources);
    }
};

}  // namespace

const SonarKind& mbesKind() {
    static const MbesKind kind;
    return kind;
}

}  // namespace sonarsim::sonar
