// Splits large meshes into spatial tiles, so that each sonar view draws only
// the tiles its frustum can see. A software renderer pays per triangle, and
// a seabed mesh is one drawable that every view would otherwise draw whole.
#pragma once

#include <osg/Node>

namespace sonarsim::scene {

constexpr unsigned kMaxTrianglesPerTile = 2048;

// Replaces, in place, every geometry under `root` with more than
// `maxTriangles` triangles by a grid of tiles over its two longest extents.
// Positions and normals are kept; nothing else reaches the G-buffer shader.
void tileLargeGeometries(osg::Node& root, unsigned maxTriangles = kMaxTrianglesPerTile);

}  // namespace sonarsim::scene
