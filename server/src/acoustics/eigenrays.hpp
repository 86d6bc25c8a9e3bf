// Eigenrays in a horizontally stratified water column: from a transducer to
// every node of a (horizontal distance, depth) grid, the direct first
// arrival's launch angle and travel time. Rays keep their azimuth; in each
// linear layer of the profile they are arcs of circles, stepped in closed
// form. Equations and sources: MODEL.md, "Refraction".
#pragma once

#include <vector>

#include "acoustics/sound_speed_profile.hpp"

namespace sonarsim::acoustics {

// A ray of parameter p = cos β / c (Snell's invariant, β the grazing angle)
// between two depths |dz| apart in a layer where c goes linearly from c1 to
// c2, with no turning point strictly inside: horizontal distance and travel
// time. Exact for any gradient, including none (no division by it).
struct RayStep {
    double dx = 0.0;  // m
    double dt = 0.0;  // s
};
RayStep layerStep(double p, double c1, double c2, double dz);

// The grid: node (col, row) lies at horizontal distance col·step and depth
// firstDepth + row·step below the surface.
struct EigenrayGridSpec {
    double sourceDepth = 0.0;  // m below the surface
    double step = 0.1;         // m between nodes, both ways
    double firstDepth = 0.0;   // m, row 0
    int columns = 0;
    int rows = 0;
    int rays = 1023;  // launched between straight down and straight up; odd, so none is level
};

struct Eigenray {
    double launch = 0.0;   // rad, elevation at the transducer, positive up
    double time = 0.0;     // s, one way
    double arrival = 0.0;  // rad, elevation of the ray's direction of travel at the node, positive up
    bool reached = false;  // false: a shadow zone, or above the surface
};

struct EigenrayGrid {
    EigenrayGridSpec spec;
    std::vector<Eigenray> nodes;  // row-major, rows × columns
    const Eigenray& at(int col, int row) const {
        return nodes[static_cast<std::size_t>(row) * spec.columns + static_cast<std::size_t>(col)];
    }
};

// Traces a fan of rays and keeps, at each node, the earliest arrival among
// the rays that reach it (interpolated between neighbouring rays of one
// branch, a branch being the rays that turned as often). A ray that reaches
// the surface ends there: its reflection is multipath, not the direct path.
// Nodes no ray reaches are in shadow.
EigenrayGrid traceEigenrays(const SoundSpeedProfile& profile, const EigenrayGridSpec& spec);

}  // namespace sonarsim::acoustics
