#include "scene/subdivision.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/MatrixTransform>
#include <osg/TriangleIndexFunctor>

#include "scene/shapes.hpp"

using namespace sonarsim;

namespace {

struct Triangles {
    const osg::Vec3Array* v = nullptr;
    const osg::Matrixd* toWorld = nullptr;
    double longest = 0.0, area = 0.0;
    unsigned count = 0;
    void operator()(unsigned a, unsigned b, unsigned c) {
        const osg::Vec3d p = osg::Vec3d((*v)[a]) * *toWorld, q = osg::Vec3d((*v)[b]) * *toWorld,
                         r = osg::Vec3d((*v)[c]) * *toWorld;
        longest = std::max({longest, (q - p).length(), (r - q).length(), (p - r).length()});
        area += 0.5 * ((q - p) ^ (r - p)).length();
        ++count;
    }
};

Triangles measure(osg::Group& root, const osg::Matrixd& toWorld) {
    osg::TriangleIndexFunctor<Triangles> t;
    t.toWorld = &toWorld;
    for (unsigned i = 0; i < root.getNumChildren(); ++i) {
        osg::Geode* geode = root.getChild(i)->asGeode();
        for (unsigned k = 0; k < geode->getNumDrawables(); ++k) {
            osg::Geometry* g = geode->getDrawable(k)->asGeometry();
            t.v = dynamic_cast<const osg::Vec3Array*>(g->getVertexArray());
            g->accept(t);
        }
    }
    return t;
}

}  // namespace

TEST(Subdivision, SplitsEveryEdgeToTheBoundInWorldMetres) {
    // A 10 m square scaled ×2: its diagonal is 28.3 m in the world, so each
    // of its two triangles is cut 10 × 10 for edges of 3 m.
    osg::ref_ptr<osg::MatrixTransform> scaled = new osg::MatrixTransform(osg::Matrixd::scale(2, 2, 2));
    scaled->addChild(scene::makePlane(Vec3(0, 0, 1), 10, 10));
    osg::ref_ptr<osg::Group> root = new osg::Group;
    root->addChild(scaled);
    const scene::SubdivisionStats s = scene::subdivideLongEdges(*root, 3.0);
    EXPECT_EQ(s.trianglesBefore, 2u);
    EXPECT_EQ(s.trianglesAfter, 200u);
    const Triangles t = measure(*scaled, osg::Matrixd::scale(2, 2, 2));
    EXPECT_EQ(t.count, 200u);
    EXPECT_LE(t.longest, 3.0 + 1e-5);
    EXPECT_NEAR(t.area, 400.0, 1e-3);  // nothing lost, nothing doubled
}

TEST(Subdivision, LeavesSmallTrianglesAsTheyAre) {
    osg::ref_ptr<osg::Group> root = new osg::Group;
    root->addChild(scene::makePlane(Vec3(0, 0, 1), 1, 1));
    const osg::Geometry* before = root->getChild(0)->asGeode()->getDrawable(0)->asGeometry();
    const scene::SubdivisionStats s = scene::subdivideLongEdges(*root, 2.0);
    EXPECT_EQ(s.trianglesAfter, s.trianglesBefore);
    EXPECT_EQ(root->getChild(0)->asGeode()->getDrawable(0)->asGeometry(), before);
}
