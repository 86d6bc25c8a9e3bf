#include "scene/shapes.hpp"

#include <algorithm>
#include <cmath>

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Shape>
#include <osg/ShapeDrawable>

namespace sonarsim::scene {

namespace {

// Curved shapes are tessellated so that the facets stray at most 5 mm from
// the true surface (a twentieth of the demo's 10 cm bins, and 2 % of the
// silhouette area of a 0.5 m sphere): n segments around a radius r leave a
// sagitta of r (1 − cos(π/n)), so n = π / acos(1 − s/r). Triangles are what
// a software renderer pays for; OSG's fixed default of 40 segments spends
// 3× more on a 1 m rock and too few on a 20 m tank.
constexpr double kMaxSagitta = 0.005;  // m
constexpr int kOsgDefaultSegments = 40;

float detailRatioFor(double radius) {
    const double segments = radius > kMaxSagitta ? kPi / std::acos(1.0 - kMaxSagitta / radius) : 8.0;
    return static_cast<float>(std::clamp(std::ceil(segments) / kOsgDefaultSegments, 0.2, 8.0));
}

osg::ref_ptr<osg::Node> shapeNode(osg::Shape* shape, double radius) {
    osg::ref_ptr<osg::TessellationHints> hints = new osg::TessellationHints;
    hints->setDetailRatio(detailRatioFor(radius));
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(new osg::ShapeDrawable(shape, hints.get()));
    return geode;
}

}  // namespace

osg::ref_ptr<osg::Node> makeBox(const Vec3& s) {
    return shapeNode(new osg::Box(osg::Vec3(), float(s.X()), float(s.Y()), float(s.Z())), 0.0);
}

osg::ref_ptr<osg::Node> makeCylinder(double radius, double length) {
    return shapeNode(new osg::Cylinder(osg::Vec3(), float(radius), float(length)), radius);
}

osg::ref_ptr<osg::Node> makeSphere(double radius) {
    return shapeNode(new osg::Sphere(osg::Vec3(), float(radius)), radius);
}

osg::ref_ptr<osg::Node> makePlane(const Vec3& normal, double sizeX, double sizeY) {
    Vec3 n = normal.Normalized();
    Vec3 u = Vec3::UnitX - n * n.Dot(Vec3::UnitX);
    if (u.Length() < 1e-6) u = Vec3::UnitY - n * n.Dot(Vec3::UnitY);
    u.Normalize();
    const Vec3 v = n.Cross(u);
    const Vec3 a = u * (sizeX / 2), b = v * (sizeY / 2);
    auto vec = [](const Vec3& p) { return osg::Vec3(float(p.X()), float(p.Y()), float(p.Z())); };
    osg::ref_ptr<osg::Vec3Array> verts = new osg::Vec3Array;
    for (const Vec3& p : {-a - b, a - b, a + b, -a + b}) verts->push_back(vec(p));
    // Per-vertex, not BIND_OVERALL: an overall normal goes through GL's
    // "current normal", which OSG caches per osg::State and so can inherit a
    // stale value from an earlier renderer on the same context.
    osg::ref_ptr<osg::Vec3Array> normals = new osg::Vec3Array(osg::Array::BIND_PER_VERTEX, 4);
    std::fill(normals->begin(), normals->end(), vec(n));
    osg::ref_ptr<osg::Geometry> geom = new osg::Geometry;
    geom->setVertexArray(verts);
    geom->setNormalArray(normals);
    geom->addPrimitiveSet(new osg::DrawArrays(GL_QUADS, 0, 4));
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(geom);
    return geode;
}

}  // namespace sonarsim::scene
