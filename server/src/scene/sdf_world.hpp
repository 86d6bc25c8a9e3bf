// Loads an SDF world (or a single model) into an OSG scene graph.
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

#include <osg/Group>

#include "acoustics/material.hpp"
#include "scene/resource_resolver.hpp"

namespace sonarsim::scene {

// Reflectivity of a visual without <sonarsim:reflectivity>.
constexpr double kDefaultReflectivity = 1.0;

struct Scene {
    osg::ref_ptr<osg::Group> root;  // world frame (ENU)
    std::size_t visuals = 0;
    std::size_t triangles = 0;
    // The surfaces the visuals use, each once: a visual's G-buffer pixels
    // carry its index here (the shader's `surface`). Materials no visual
    // uses are not in it.
    std::vector<acoustics::Material> surfaces;
};

// Box, cylinder, sphere, plane and mesh visuals; models nested at any depth,
// with model, link and visual poses composed (each resolved against its
// parent frame, honouring relative_to).
//
// A visual's surface, the first that applies (declare xmlns:sonarsim on <sdf>):
// 1. <sonarsim:material>NAME</sonarsim:material>, a material of `materials`;
// 2. <sonarsim:reflectivity> in [0, 1]: a Lambert μ of its own;
// 3. a word of its SDF material script name ("Gazebo/Sand") that names a material;
// 4. a word of the visual's name ("steel_pipe") that names a material;
// 5. else a Lambert μ of kDefaultReflectivity.
// Throws SceneError naming the file, and the visual where one is at fault.
Scene loadSdfWorld(const std::filesystem::path& file, const ResourceResolver& resolver,
                   const std::vector<acoustics::Material>& materials = acoustics::builtinMaterials());

}  // namespace sonarsim::scene
