#include "daemon/head_kinds/kind_support.hpp"

#include <algorithm>
#include <cmath>

#include "daemon/config_fields.hpp"

namespace sonarsim::daemon {

using sonar::ConfigError;

void checkLines(const HeadSpec& spec, const std::string& at, bool allowRemote,
                std::initializer_list<io::Endpoint::Kind> served, const std::string& servedText, bool needed) {
    const std::string label = spec.kind->label();
    if (spec.listen.empty() && needed) throw ConfigError(at + ".listen: a " + label + " needs a line: " + servedText);
    for (const auto& url : spec.listen) {
        const io::Endpoint endpoint = endpointAt(url, at + ".listen");
        if (std::find(served.begin(), served.end(), endpoint.kind) == served.end())
            throw ConfigError(at + ".listen: " + url + ": " + spec.kind->article() + " " + label + " is served on " +
                              servedText);
        checkReach(endpoint, url, allowRemote, at + ".listen");
    }
}

bool DbWindow::read(const std::string& key, const YAML::Node& value, const std::string& field) {
    if (key == "db_min")
        dbMin = scalar<double>(value, field);
    else if (key == "db_max")
        dbMax = scalar<double>(value, field);
    else
        return false;
    return true;
}

void DbWindow::validate(const std::string& at) const {
    if (!(std::isfinite(dbMin) && std::isfinite(dbMax) && dbMax > dbMin))
        throw ConfigError(at + ".db_max: must be finite and above db_min");
}

}  // namespace sonarsim::daemon
