#include "scene/resource_resolver.hpp"

#include <algorithm>
#include <cstdlib>
#include <iterator>
#include <sstream>

#include "scene/scene_error.hpp"

namespace sonarsim::scene {

namespace fs = std::filesystem;

namespace {
bool startsWith(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

// `p` with symlinks, "." and ".." resolved as far as it exists.
fs::path realPath(const fs::path& p) {
    std::error_code ec;
    const fs::path real = fs::weakly_canonical(p, ec);
    return ec ? fs::absolute(p).lexically_normal() : real;
}

// Whether `p`, resolved, is `root` or lies below it.
bool isWithin(const fs::path& p, const fs::path& root) {
    if (root.empty()) return false;  // no folder: it must not mean every folder
    const fs::path real = realPath(p), top = realPath(root);
    const auto t = std::mismatch(real.begin(), real.end(), top.begin(), top.end()).second;
    // A trailing separator leaves an empty last element.
    return t == top.end() || (std::next(t) == top.end() && t->empty());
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

std::vector<fs::path> ResourceResolver::folders(const fs::path& baseDir) const {
    std::vector<fs::path> all{baseDir};
    all.insert(all.end(), searchPaths_.begin(), searchPaths_.end());
    return all;
}

std::optional<std::string> ResourceResolver::refusal(const fs::path& file, const fs::path& baseDir,
                                                     const std::string& what) const {
    const auto within = [&](const fs::path& root) { return isWithin(file, root); };
    if (within(baseDir) || std::any_of(searchPaths_.begin(), searchPaths_.end(), within)) return std::nullopt;
    std::string msg = what + " names " + realPath(file).string() +
                      ", outside the folders a scene may read from: " + baseDir.string() + " (the SDF file's)";
    for (const auto& root : searchPaths_) msg += ", " + root.string();
    return msg + "; add its folder to resource_path to allow it";
}

fs::path ResourceResolver::resolve(const std::string& uri, const fs::path& baseDir, Kind kind) const {
    const std::string what = (kind == Kind::Mesh ? "mesh URI '" : "include URI '") + uri + "'";
    std::vector<fs::path> tried;
    auto found = [&](const fs::path& p) {
        if (const auto why = refusal(p, baseDir, what)) throw SceneError(*why);
        tried.push_back(p);
        std::error_code ec;  // one it may not stat is not there, for this purpose
        return fs::is_regular_file(p, ec) || (kind == Kind::Include && fs::is_directory(p, ec));
    };
    if (startsWith(uri, "model://")) {
        const fs::path rest = uri.substr(8);
        std::vector<fs::path> places{baseDir / rest};
        if (!rest.empty() && *rest.begin() == baseDir.filename())
            places.push_back(baseDir / rest.lexically_relative(*rest.begin()));
        for (const auto& root : searchPaths_) places.push_back(root / rest);
        for (const auto& p : places)
            if (found(p)) return realPath(p);
    } else if (startsWith(uri, "file://")) {
        const fs::path p(uri.substr(7));
        if (found(p.is_absolute() ? p : baseDir / p)) return realPath(tried.back());
    } else if (uri.find("://") != std::string::npos) {
        throw SceneError(what + ": only file://, model:// and plain paths are supported");
    } else {
        const fs::path p(uri);
        if (found(p.is_absolute() ? p : baseDir / p)) return realPath(tried.back());
    }
    std::string msg = (kind == Kind::Mesh ? "mesh" : "include") + std::string(" not found: '") + uri + "' (tried";
    for (const auto& p : tried) msg += " " + p.string();
    throw SceneError(msg + ")");
}

}  // namespace sonarsim::scene
