// Resolves the URIs of SDF files (meshes, includes) to local paths, and
// confines every file a scene reads to the SDF file's folder and the search
// path, so that a scene cannot make the daemon read files elsewhere
// (/etc/passwd, ../../secret).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sonarsim::scene {

class ResourceResolver {
public:
    // What a URI names: a mesh is a file; an SDF <include>, a file or a model folder.
    enum class Kind { Mesh, Include };

    // `searchPaths` are where model://NAME/... is looked up, in order.
    explicit ResourceResolver(std::vector<std::filesystem::path> searchPaths = {});

    // The search path from the environment, in priority order:
    // SONARSIM_RESOURCE_PATH, GZ_SIM_RESOURCE_PATH, IGN_GAZEBO_RESOURCE_PATH,
    // SDF_PATH (each colon-separated), as Gazebo users already set them.
    static std::vector<std::filesystem::path> environmentPaths();

    // file:///abs, /abs, relative (to `baseDir`, the SDF file's folder) and
    // model://NAME/rest (in `baseDir`, then the search path; a model that
    // names itself, model://NAME where `baseDir` is NAME, is in `baseDir`).
    // The file it names, its symlinks followed, must lie in `baseDir` or a
    // search-path folder; it comes back with its symlinks resolved, so what is
    // opened is what was checked. Throws SceneError naming the URI and every
    // place tried, or, for a file elsewhere, the URI and the folders allowed.
    std::filesystem::path resolve(const std::string& uri, const std::filesystem::path& baseDir,
                                  Kind kind = Kind::Mesh) const;

    // Where a scene file in `baseDir` may read from: `baseDir`, then the search path.
    std::vector<std::filesystem::path> folders(const std::filesystem::path& baseDir) const;

    // Why `file` may not be read by a scene file in `baseDir` ("WHAT names
    // FILE, outside the folders a scene may read from: ..."), or nothing if
    // it may. `what` says who asks for it.
    std::optional<std::string> refusal(const std::filesystem::path& file, const std::filesystem::path& baseDir,
                                       const std::string& what) const;

private:
    std::vector<std::filesystem::path> searchPaths_;
};

}  // namespace sonarsim::scene
