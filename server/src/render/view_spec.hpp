// One perspective view of a sonar's field, as the renderer draws it.
#pragma once

#include <vector>

namespace sonarsim::render {

// A vertical map of the world, z ↦ scale · z + offset with scale ±1: with
// −1 the scene's mirror image in a horizontal plane, with 1 a vertical
// shift. Drawn through one, a view sees the image sources of paths that
// bounce between horizontal planes (GBufferRenderer::setSeaSurface).
struct VerticalImage {
    double scale = 1.0;
    double offset = 0.0;
    bool identity() const { return scale == 1.0 && offset == 0.0; }
};

// A pinhole view rotated about the sonar's up axis. Its image plane at unit
// focal length spans [-tanHalfWidth, tanHalfWidth] × [-tanHalfHeight,
// tanHalfHeight]; pixel (col, row) has row 0 at the bottom, as GL reads it.
struct ViewSpec {
    double yaw = 0.0;  // bearing of the optical axis, rad, positive to starboard
    double tanHalfWidth = 0.0;
    double tanHalfHeight = 0.0;
    int width = 0;  // pixels
    int height = 0;
    VerticalImage image;  // the world as this view draws it
};

// The float G-buffer of one view, read back as GL stores it (bottom row first).
struct GBuffer {
    int width = 0;
    int height = 0;
    // Per pixel: range (m), cos(incidence), surface index (scene::Scene::surfaces), hit (1) or miss (0).
    std::vector<float> rgba;
    // Per pixel: d range / d column and d range / d row, m per pixel.
    std::vector<float> rangeGradient;
};

}  // namespace sonarsim::render
