// Loads an SDF world (or a single model) into an OSG scene graph.
#pragma once

#include <osg/Group>

#include <cstddef>
#include <filesystem>

#include "scene/resource_resolver.hpp"

namespace sonarsim::scene {

// Reflectivity of a visual without <sonarsim:reflectivity>.
constexpr double kDefaultReflectivity = 1.0;

struct Scene {
    osg::ref_ptr<osg::Group> root;  // world frame (ENU)
    std::size_t visuals = 0;
    std::size_t triangles = 0;
};

// Box, cylinder, sphere, plane and mesh visuals; models nested at any depth,
// with model, link and visual poses composed (each resolved against its
// parent frame, honouring relative_to). A visual may carry
// <sonarsim:reflectivity> in [0, 1] (declare xmlns:sonarsim on <sdf>).
// Throws SceneError naming the file, and the visual where one is at fault.
Scene loadSdfWorld(const std::filesystem::path& file, const ResourceResolver& resolver);

}  // namespace sonarsim::scene
