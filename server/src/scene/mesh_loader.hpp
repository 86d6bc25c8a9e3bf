// Loads mesh files through osgDB (obj, stl, dae, ply, osgt, ...).
#pragma once

#include <osg/Node>

#include <filesystem>

namespace sonarsim::scene {

// Every geometry comes back with normals, and large meshes tiled
// (mesh_tiling.hpp). Throws SceneError naming the file when osgDB cannot
// read it.
osg::ref_ptr<osg::Node> loadMesh(const std::filesystem::path& file);

}  // namespace sonarsim::scene
