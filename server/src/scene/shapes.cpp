#include "scene/shapes.hpp"

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Shape>
#include <osg/ShapeDrawable>

namespace sonarsim::scene {

namespace {
osg::ref_ptr<osg::Node> shapeNode(osg::Shape* shape) {
    osg::ref_ptr<osg::TessellationHints> hints = new osg::TessellationHints;
    // Curved surfaces are faceted; 2× OSG's default keeps the facets of a
    // metre-sized cylinder well under a beam width at typical ranges.
    hints->setDetailRatio(2.0f);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(new osg::ShapeDrawable(shape, hints.get()));
    return geode;
}
}  // namespace

osg::ref_ptr<osg::Node> makeBox(const Vec3& s) {
    return shapeNode(new osg::Box(osg::Vec3(), float(s.X()), float(s.Y()), float(s.Z())));
}

osg::ref_ptr<osg::Node> makeCylinder(double radius, double length) {
    return shapeNode(new osg::Cylinder(osg::Vec3(), float(radius), float(length)));
}

osg::ref_ptr<osg::Node> makeSphere(double radius) { return shapeNode(new osg::Sphere(osg::Vec3(), float(radius))); }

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
    for (auto& normal : *normals) normal = vec(n);
    osg::ref_ptr<osg::Geometry> geom = new osg::Geometry;
    geom->setVertexArray(verts);
    geom->setNormalArray(normals);
    geom->addPrimitiveSet(new osg::DrawArrays(GL_QUADS, 0, 4));
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(geom);
    return geode;
}

}  // namespace sonarsim::scene
