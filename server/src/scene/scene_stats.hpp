#pragma once

#include <cstddef>

#include <osg/Node>

namespace sonarsim::scene {

// Number of triangles the node draws (quads and strips counted as triangles).
std::size_t countTriangles(osg::Node& node);

}  // namespace sonarsim::scene
