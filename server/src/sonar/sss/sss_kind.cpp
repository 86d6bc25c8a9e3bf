#include "sonar/sss/sss_kind.hpp"

#include <sstream>

#include "sonar/sss/sss_model.hpp"

namespace sonarsim::sonar {

namespace {

class SssKind final : public SonarKind {
public:
    std::string type() const override { return "sss"; }
    std::string summary() const override {
        return "side-scan sonar: a port and a starboard fan beam, one line each per ping";
    }
    SonarSpec defaults() const override { return sssSpec(SssConfig{}); }

    const FieldTable& fields() const override {
        static const FieldTable table = [] {
            using L = SssLimits;
            const double deg = deg2rad(1.0);
            const Interval width{rad2deg(L::kMinBeamWidth), rad2deg(L::kMaxBeamWidth)};
            FieldTable t{
                numberField(
                    "horizontal_beamwidth_deg", "fov", "deg", deg, width, "-3 dB width along-track",
                    [](SonarSpec & s) -> auto& { return s.fls.fovHorizontal; }),
                numberField(
                    "vertical_beamwidth_deg", "aperture", "deg", deg,
                    Interval{0, rad2deg(FlsLimits::kMaxAperture), true},
                    "-3 dB width across-track, about the beam axis",
                    [](SonarSpec & s) -> auto& { return s.fls.apertureVertical; }),
                numberField(
                    "tilt_deg", "tilt", "deg", deg, Interval{0, rad2deg(L::kMaxTilt)},
                    "each beam's axis below the horizontal",
                    [](SonarSpec & s) -> auto& { return s.options.as<SssConfig>().tilt; }),
                fixedField("beams", "beams", 2, "an sss has two beams (port and starboard)", "port and starboard"),
            };
            for (auto& f : commonFields()) t.push_back(std::move(f));
            return t;
        }();
        return table;
    }

    // Its fields' limits are all there is to it.
    void check(const SonarSpec&) const override {}
    // None yet: no side-scan head's numbers are at hand with their sources.
    std::vector<Preset> presets() const override { return {}; }

    std::string describe(const SonarSpec& s) const override {
        std::ostringstream os;
        os << "SSS, port and starboard, " << s.fls.bins << " bins";
        return os.str();
    }

    std::unique_ptr<SonarModel> makeModel(const SonarSpec& spec, const RenderResources& resources) const override {
        return std::make_unique<SssModel>(spec, resources);
    }
};

}  // namespace

const SonarKind& sssKind() {
    static const SssKind kind;
    return kind;
}

void setSss(SonarSpec& spec, const SssConfig& config) {
    spec.kind = &sssKind();
    spec.fls = channelConfig(config, spec.fls);
    spec.options = KindOptions(config);
}

SonarSpec sssSpec(const SssConfig& config, const FlsConfig& base) {
    SonarSpec spec;
    spec.name = "sss";
    spec.fls = base;
    setSss(spec, config);
    return spec;
}

SssConfig sssConfig(const SonarSpec& spec) { return withChannel(spec.options.as<SssConfig>(), spec.fls); }

}  // namespace sonarsim::sonar
