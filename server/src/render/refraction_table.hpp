// Where the renderer draws each vertex when the water bends sound: the
// shader's REFRACTION variant (shaders/gbuffer.vert) moves a vertex from its
// true place to where a sonar would put it, at its true azimuth, its
// eigenray's launch elevation and the range its travel time gives. What the
// table holds is the sonar room's (sonar/refraction.hpp); its layout is the
// shader's contract.
#pragma once

#include <vector>

namespace sonarsim::render {

// A grid over (horizontal distance from the sonar, depth below the surface):
// node (col, row) lies at col·step and firstDepth + row·step. Each node holds
// four floats, each against the straight ray to the node:
//   Δrange (m), Δelevation (rad, launch minus straight), Δarrival (rad, the
//   ray's direction at the node minus straight), reached (1, or 0 in a
//   shadow zone, where nothing echoes).
// The shader interpolates bilinearly between nodes and clamps at the edges.
struct RefractionTable {
    int columns = 0;
    int rows = 0;
    double step = 0.0;          // m
    double firstDepth = 0.0;    // m
    double sourceDepth = 0.0;   // m, the sonar's
    std::vector<float> texels;  // rows × columns × 4
};

}  // namespace sonarsim::render
