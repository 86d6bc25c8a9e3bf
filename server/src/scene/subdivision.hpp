// Splits triangles until no edge is longer than a bound. A vertex shader
// that moves vertices along a curved map (refraction's warp) bends a
// triangle only at its corners; smaller triangles follow the map closer.
#pragma once

#include <osg/Node>

namespace sonarsim::scene {

struct SubdivisionStats {
    unsigned trianglesBefore = 0;
    unsigned trianglesAfter = 0;
};

// Every triangle under `root` whose longest edge, in world metres (the
// transforms above it applied), exceeds `maxEdge` is cut into n² by a
// regular grid, n = ⌈longest / maxEdge⌉; positions and normals are
// interpolated. Geometries left large are then tiled (mesh_tiling.hpp) so
// that each view still draws only what it sees.
SubdivisionStats subdivideLongEdges(osg::Node& root, double maxEdge);

}  // namespace sonarsim::scene
