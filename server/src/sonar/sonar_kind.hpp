// A kind of sonar (FLS, MSIS, SSS, MBES) as one unit: its config fields
// (one table, sonar/field_table.hpp), its defaults, presets and checks, how
// fast it pings and the model that renders it. Each kind lives in a folder
// of its own; sonar/sonar_kinds.cpp registers them, and nothing else names one.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sonar/field_table.hpp"
#include "sonar/sonar_spec.hpp"

namespace sonarsim::sonar {

class SonarModel;
struct RenderResources;

// A named set of field values (a real head's, or a paper's setup), applied
// before the sonar's own keys. Each cites its sources where it is defined.
struct Preset {
    std::string name;
    void (*apply)(SonarSpec&);
};

class SonarKind {
public:
    virtual ~SonarKind() = default;
    // As a config's `type:` names it, and the wire's SonarType ends in (SONAR_TYPE_FLS).
    virtual std::string type() const = 0;
    virtual std::string summary() const = 0;  // one line, for --help and the docs
    // Its spec before any preset or key: the kind, its beam, its options.
    virtual SonarSpec defaults() const = 0;
    // Every key of its config besides name, type, preset, mount, acoustics
    // and render_size, which every kind reads alike.
    virtual const FieldTable& fields() const = 0;
    // What spans fields (max_range above min_range, a sector's ends); after
    // each field's own limits. Throws ConfigError("KEY: ...").
    virtual void check(const SonarSpec& spec) const = 0;
    virtual std::vector<Preset> presets() const = 0;
    virtual double pingRate(const SonarSpec& spec) const { return spec.fls.pingRate(); }
    // "256 beams x 500 bins": what the daemon says it serves.
    virtual std::string describe(const SonarSpec& spec) const = 0;
    virtual std::unique_ptr<SonarModel> makeModel(const SonarSpec& spec, const RenderResources& resources) const = 0;
};

// Every kind, the default (FLS) first.
const std::vector<const SonarKind*>& sonarKinds();
// The kind named `type`; throws ConfigError("<field>: expected fls, msis, …") otherwise.
const SonarKind& sonarKind(const std::string& type, const std::string& field);

// `spec` checked: each field's limits (its kind's table), then its kind's
// own checks, then what spans the beam's fields (checkBeam). Throws
// ConfigError("KEY: ...").
void validate(const SonarSpec& spec);

// Every kind's keys as a Markdown table (key, kinds, unit, limits,
// description), for the README; one row per key, in the order first met.
std::string fieldTableMarkdown();

}  // namespace sonarsim::sonar
