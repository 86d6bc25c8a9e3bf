#include "sonar/sonar_kind.hpp"

#include <algorithm>
#include <sstream>

#include "sonar/sonar_model.hpp"

namespace sonarsim::sonar {

const SonarKind& defaultSonarKind() { return *sonarKinds().front(); }

const SonarKind& sonarKind(const std::string& type, const std::string& field) {
    std::vector<std::string> names;
    for (const SonarKind* kind : sonarKinds()) {
        if (kind->type() == type) return *kind;
        names.push_back(kind->type());
    }
    throw ConfigError(field + ": expected " + oneOf(names) + ", got '" + type + "'");
}

std::unique_ptr<SonarModel> makeSonarModel(const SonarSpec& spec, const RenderResources& resources) {
    return spec.kind->makeModel(spec, resources);
}

void validate(const SonarSpec& spec) {
    checkLimits(spec.kind->fields(), spec);
    spec.kind->check(spec);
    checkBeam(spec.fls);
}

std::string fieldTableMarkdown() {
    // One row per key and meaning: a key that two kinds share alike is one
    // row naming both; one they mean differently (beam_width_deg) is a row each.
    struct Row {
        std::string key, unit, limits, wire, description, kinds;
    };
    std::vector<Row> rows;
    for (const SonarKind* kind : sonarKinds()) {
        for (const auto& f : kind->fields()) {
            std::string limits;
            if (f.type == Field::Type::Choice)
                for (std::size_t i = 0; i < f.choices.size(); ++i) limits += (i ? ", " : "") + f.choices[i];
            else if (f.limits)
                limits = f.limits->text();
            Row row{f.key, f.unit, limits, f.proto.empty() ? "" : "`" + f.proto + "`", f.description, kind->type()};
            const auto same = std::find_if(rows.begin(), rows.end(), [&](const Row& r) {
                return r.key == row.key && r.unit == row.unit && r.limits == row.limits && r.wire == row.wire &&
                       r.description == row.description;
            });
            if (same == rows.end())
                rows.push_back(row);
            else
                same->kinds += ", " + kind->type();
        }
    }
    std::ostringstream os;
    os << "| key | kinds | unit | limits | wire field | what it is |\n";
    os << "|---|---|---|---|---|---|\n";
    for (const auto& r : rows)
        os << "| `" << r.key << "` | " << r.kinds << " | " << r.unit << " | " << r.limits << " | " << r.wire << " | "
           << r.description << " |\n";
    return os.str();
}

}  // namespace sonarsim::sonar
