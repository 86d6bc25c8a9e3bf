#include "sonar/fls/fls_kind.hpp"

#include <sstream>

#include "sonar/fls/fls_model.hpp"
#include "sonar/presets.hpp"

namespace sonarsim::sonar {

namespace {

class FlsKind final : public SonarKind {
public:
    std::string type() const override { return "fls"; }
    std::string summary() const override { return "forward-looking imaging sonar: a horizontal fan of beams"; }
    SonarSpec defaults() const override { return SonarSpec{}; }

    const FieldTable& fields() const override {
        static const FieldTable table = [] {
            using L = FlsLimits;
            const double deg = deg2rad(1.0);
            FieldTable t{
                numberField(
                    "fov_deg", "fov", "deg", deg, Interval{rad2deg(L::kMinFov), rad2deg(L::kMaxFov)},
                    "horizontal field of the fan", [](SonarSpec & s) -> auto& { return s.fls.fovHorizontal; }),
                numberField(
                    "aperture_deg", "aperture", "deg", deg, Interval{0, rad2deg(L::kMaxAperture), true},
                    "vertical (true-elevation) aperture",
                    [](SonarSpec & s) -> auto& { return s.fls.apertureVertical; }),
                numberField(
                    "beams", "beams", "", 1.0, Interval{1, L::kMaxBeams}, "beams across the fan",
                    [](SonarSpec & s) -> auto& { return s.fls.beams; }),
                numberField(
                    "beam_width_deg", "", "deg", deg, Interval{rad2deg(L::kMinBeamWidth), rad2deg(L::kMaxBeamWidth)},
                    "-3 dB width of each receive beam, at most fov_deg; unset: the beam spacing",
                    [](SonarSpec & s) -> auto& { return s.fls.receiveBeamWidth; }),
                numberField(
                    "views", "", "", 1.0, Interval{1, L::kMaxViews},
                    "views the fan is rendered in, at most 120 degrees each; unset: at most 90 each",
                    [](SonarSpec & s) -> auto& { return s.fls.views; }),
            };
            for (auto& f : commonFields()) t.push_back(std::move(f));
            return t;
        }();
        return table;
    }

    // The beam's own validation (sonar::validate(FlsConfig)) checks what spans fields.
    void check(const SonarSpec&) const override {}
    std::vector<Preset> presets() const override { return flsPresets(); }

    std::string describe(const SonarSpec& s) const override {
        std::ostringstream os;
        os << s.fls.beams << " beams x " << s.fls.bins << " bins";
        return os.str();
    }

    std::unique_ptr<SonarModel> makeModel(const SonarSpec& spec, const RenderResources& resources) const override {
        return std::make_unique<FlsModel>(spec, resources);
    }
};

}  // namespace

const SonarKind& flsKind() {
    static const FlsKind kind;
    return kind;
}

}  // namespace sonarsim::sonar
