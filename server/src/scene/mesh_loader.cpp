#include "scene/mesh_loader.hpp"

#include <osgDB/ReadFile>
#include <osgDB/Registry>

#include "scene/mesh_tiling.hpp"
#include "scene/scene_error.hpp"

namespace sonarsim::scene {

osg::ref_ptr<osg::Node> loadMesh(const std::filesystem::path& file) {
    osg::ref_ptr<osgDB::Options> options = new osgDB::Options;
    // Keep the meshes' faces as authored; the obj plugin otherwise reorders
    // winding, which the two-sided shader does not need.
    options->setOptionString("noRotation");
    osg::ref_ptr<osg::Node> node = osgDB::readRefNodeFile(file.string(), options.get());
    if (!node)
        throw SceneError("mesh '" + file.string() + "' could not be read by osgDB (unsupported or corrupt file)");
    tileLargeGeometries(*node);
    return node;
}

}  // namespace sonarsim::scene
