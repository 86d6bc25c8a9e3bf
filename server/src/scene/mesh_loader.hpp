// Loads mesh files through osgDB (obj, stl, dae, ply, osgt, ...).
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include <osg/Node>

namespace sonarsim::scene {

// Why a mesh may not read a file it refers to (an OBJ's mtllib, a texture,
// an external node), or nothing if it may.
using FileGuard =
    std::function<std::optional<std::string>(const std::filesystem::path& file, const std::string& asked)>;

// Every geometry comes back with normals, and large meshes tiled
// (mesh_tiling.hpp). Every file the mesh's plugin looks up through osgDB is
// put to `mayRead` before it is opened, and a remote URL is refused, also for
// what its nodes load later (they keep `mayRead`). Throws SceneError naming
// the file when osgDB cannot read it, or what was refused.
osg::ref_ptr<osg::Node> loadMesh(const std::filesystem::path& file, FileGuard mayRead);

}  // namespace sonarsim::scene
