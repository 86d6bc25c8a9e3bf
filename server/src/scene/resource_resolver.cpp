#include "scene/resource_resolver.hpp"

#include <cstdlib>
#include <sstream>

#include "scene/scene_error.hpp"

namespace sonarsim::scene {

namespace fs = std::filesystem;

namespace {
bool startsWith(const std::string& s, const std::string& prefix) {
    return s.compare(0, prefix.size(), prefix) == 0;
}

void appendSplit(const char* value, std::vector<fs::path>& out) {
    if (!value) return;
    std::stringstream ss(value);
    std::string item;
    while (std::getline(ss, item, ':'))
        if (!item.empty()) out.emplace_back(item);
}
}  // namespace

ResourceResolver::ResourceResolver(std::vector<fs::path> searchPaths) : searchPaths_(std::move(searchPaths)) {}

std::vector<fs::path> ResourceResolver::environmentPaths() {
    std::vector<fs::path> paths;
    for (const char* var : {"SONARSIM_RESOURCE_PATH", "GZ_SIM_RESOURCE_PATH", "IGN_GAZEBO_RESOURCE_PATH", "SDF_PATH"})
        appendSplit(std::getenv(var), paths);
    return paths;
}

fs::path ResourceResolver::resolve(const std::string& uri, const fs::path& baseDir) const {
    std::vector<fs::path> tried;
    auto found = [&](const fs::path& p) {
        tried.push_back(p);
        return fs::is_regular_file(p);
    };
    if (startsWith(uri, "model://")) {
        const std::string rest = uri.substr(8);
        std::vector<fs::path> roots{baseDir, baseDir.parent_path()};
        roots.insert(roots.end(), searchPaths_.begin(), searchPaths_.end());
        for (const auto& root : roots)
            if (found(root / rest)) return root / rest;
    } else if (startsWith(uri, "file://")) {
        const fs::path p(uri.substr(7));
        if (found(p.is_absolute() ? p : baseDir / p)) return tried.back();
    } else if (uri.find("://") != std::string::npos) {
        throw SceneError("mesh URI '" + uri + "': only file://, model:// and plain paths are supported");
    } else {
        const fs::path p(uri);
        if (found(p.is_absolute() ? p : baseDir / p)) return tried.back();
    }
    std::string msg = "mesh not found: '" + uri + "' (tried";
    for (const auto& p : tried) msg += " " + p.string();
    throw SceneError(msg + ")");
}

}  // namespace sonarsim::scene
