#include "daemon/head_kind.hpp"

#include <stdexcept>

#include "sonar/field_table.hpp"
#include "sonar/fls_config.hpp"

namespace sonarsim::daemon {

void HeadKind::readKey(HeadOptions&, const std::string& key, const YAML::Node&, const std::string&) const {
    throw std::logic_error(std::string("head type ") + type() + " lists no key '" + key + "'");
}

const HeadKind& headKind(const std::string& type, const std::string& field) {
    std::vector<std::string> types;
    for (const HeadKind* kind : headKinds()) {
        if (type == kind->type()) return *kind;
        types.push_back(kind->type());
    }
    throw sonar::ConfigError(field + ": expected " + sonar::oneOf(types) + ", got '" + type + "'");
}

HeadTiming headTiming(const HeadSpec& spec, bool paced) {
    HeadTiming timing;
    if (!spec.realisticTiming) return timing;
    timing.turnTime = spec.kind->turnTime(spec);
    timing.echo = true;
    timing.lineRate = paced ? spec.baud / 10.0 : 0.0;
    return timing;
}

}  // namespace sonarsim::daemon
