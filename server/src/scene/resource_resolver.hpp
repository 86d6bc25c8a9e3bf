// Resolves the mesh URIs of SDF files to local paths.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace sonarsim::scene {

class ResourceResolver {
public:
    // `searchPaths` are where model://NAME/... is looked up, in order.
    explicit ResourceResolver(std::vector<std::filesystem::path> searchPaths = {});

    // The search path from the environment, in priority order:
    // SONARSIM_RESOURCE_PATH, GZ_SIM_RESOURCE_PATH, IGN_GAZEBO_RESOURCE_PATH,
    // SDF_PATH (each colon-separated), as Gazebo users already set them.
    static std::vector<std::filesystem::path> environmentPaths();

    // file:///abs, /abs, relative (to `baseDir`, the SDF file's folder) and
    // model://NAME/rest (in `baseDir`, its parent, then the search path).
    // Throws SceneError naming the URI and every place tried.
    std::filesystem::path resolve(const std::string& uri, const std::filesystem::path& baseDir) const;

private:
    std::vector<std::filesystem::path> searchPaths_;
};

}  // namespace sonarsim::scene
