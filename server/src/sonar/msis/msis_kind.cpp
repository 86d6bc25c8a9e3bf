#include "sonar/msis/msis_kind.hpp"

#include <sstream>

#include "sonar/msis/msis_model.hpp"
#include "sonar/msis/scan_schedule.hpp"
#include "sonar/presets.hpp"

namespace sonarsim::sonar {

namespace {

MsisConfig& scan(SonarSpec& s) { return s.options.as<MsisConfig>(); }

class MsisKind final : public SonarKind {
public:
    std::string type() const override { return "msis"; }
    std::string summary() const override { return "mechanical scanning imaging sonar: one beam on a turning head"; }
    SonarSpec defaults() const override { return msisSpec(MsisConfig{}); }

    const FieldTable& fields() const override {
        static const FieldTable table = [] {
            using L = MsisLimits;
            const double deg = deg2rad(1.0);
            FieldTable t{
                numberField(
                    "beam_width_deg", "fov", "deg", deg, Interval{rad2deg(L::kMinBeamWidth), rad2deg(L::kMaxBeamWidth)},
                    "horizontal width of the beam", [](SonarSpec & s) -> auto& { return s.fls.fovHorizontal; }),
                numberField(
                    "aperture_deg", "aperture", "deg", deg, Interval{0, rad2deg(FlsLimits::kMaxAperture), true},
                    "vertical (true-elevation) aperture",
                    [](SonarSpec & s) -> auto& { return s.fls.apertureVertical; }),
                fixedField("beams", "beams", 1, "an msis has one beam", "one beam"),
                numberField(
                    "step_deg", "step", "deg", deg, Interval{0, rad2deg(L::kMaxStep), true}, "head motion per ping",
                    [](SonarSpec & s) -> auto& { return scan(s).step; }),
                numberField(
                    "sector_start_deg", "sector_start", "deg", deg, Interval{-180, 180},
                    "first head angle, + starboard", [](SonarSpec & s) -> auto& { return scan(s).sectorStart; }),
                numberField(
                    "sector_stop_deg", "sector_stop", "deg", deg, std::nullopt,
                    "last head angle of a sector scan, in (sector_start_deg, sector_start_deg + 360]",
                    [](SonarSpec & s) -> auto& { return scan(s).sectorStop; }),
                choiceField(
                    "mode", "scan_mode", {"continuous", "sector"},
                    "continuous: round and round from sector_start_deg; sector: back and forth",
                    [](const SonarSpec& s) {
                        return s.options.as<MsisConfig>().mode == ScanMode::Sector ? std::string("sector")
                                                                                   : std::string("continuous");
                    },
                    [](SonarSpec& s, const std::string& v) { scan(s).mode = parseScanMode(v, "mode"); }),
                numberField(
                    "motor_step_time", "motor_step_time", "s", 1.0, Interval{0, L::kMaxMotorStepTime},
                    "time the motor takes per step", [](SonarSpec & s) -> auto& { return scan(s).motorStepTime; }),
            };
            for (auto& f : commonFields()) t.push_back(std::move(f));
            for (const char* key : {"step_deg", "sector_start_deg", "sector_stop_deg", "mode"})
                for (auto& f : t)
                    if (f.key == key) f.restartsScan = true;
            return t;
        }();
        return table;
    }

    void check(const SonarSpec& spec) const override {
        const MsisConfig& m = spec.options.as<MsisConfig>();
        if (!(m.sectorStop > m.sectorStart && m.sectorStop <= m.sectorStart + 2.0 * kPi))
            failField("sector_stop_deg", "must be within (sector_start_deg, sector_start_deg + 360] degrees",
                      rad2deg(m.sectorStop));
    }
    std::vector<Preset> presets() const override { return msisPresets(); }
    double pingRate(const SonarSpec& spec) const override { return 1.0 / pingInterval(msisConfig(spec), 1); }

    std::string describe(const SonarSpec& s) const override {
        std::ostringstream os;
        os << "MSIS, " << rad2deg(msisConfig(s).step) << " deg steps, " << s.fls.bins << " bins";
        return os.str();
    }

    std::unique_ptr<SonarModel> makeModel(const SonarSpec& spec, const RenderResources& resources) const override {
        return std::make_unique<MsisModel>(spec, resources);
    }
};

}  // namespace

const SonarKind& msisKind() {
    static const MsisKind kind;
    return kind;
}

void setMsis(SonarSpec& spec, const MsisConfig& config) {
    spec.kind = &msisKind();
    spec.fls = beamConfig(config, spec.fls);
    spec.options = KindOptions(config);
}

SonarSpec msisSpec(const MsisConfig& config, const FlsConfig& base) {
    SonarSpec spec;
    spec.name = "msis";
    spec.fls = base;
    setMsis(spec, config);
    return spec;
}

MsisConfig msisConfig(const SonarSpec& spec) { return withBeam(spec.options.as<MsisConfig>(), spec.fls); }

}  // namespace sonarsim::sonar
