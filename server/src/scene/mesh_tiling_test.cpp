// Large meshes are split into tiles without losing or moving a triangle.
#include "scene/mesh_tiling.hpp"

#include <gtest/gtest.h>
#include <osg/Geode>
#include <osg/Geometry>

#include "scene/scene_stats.hpp"

using namespace sonarsim;

namespace {

// An n × n grid of unit cells in the z = 0 plane, 2 n² triangles, one normal overall.
osg::ref_ptr<osg::Geode> grid(int n) {
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) v->push_back(osg::Vec3(float(i), float(j), 0));
    osg::ref_ptr<osg::DrawElementsUInt> idx = new osg::DrawElementsUInt(GL_TRIANGLES);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const unsigned a = unsigned(j * (n + 1) + i), b = a + 1, c = a + unsigned(n) + 1, d = c + 1;
            for (unsigned k : {a, b, d, a, d, c}) idx->push_back(k);
        }
    osg::ref_ptr<osg::Vec3Array> normal = new osg::Vec3Array(osg::Array::BIND_OVERALL);
    normal->push_back(osg::Vec3(0, 0, 1));
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    g->setVertexArray(v);
    g->setNormalArray(normal);
    g->addPrimitiveSet(idx);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(g);
    return geode;
}

}  // namespace

TEST(MeshTiling, SplitsALargeMeshIntoAGridAndKeepsEveryTriangle) {
    auto geode = grid(100);  // 20,000 triangles
    const osg::BoundingBox before = geode->getDrawable(0)->getBoundingBox();
    scene::tileLargeGeometries(*geode, 2048);
    // ceil(sqrt(20000 / 2048)) = 4: a 4 × 4 grid of 25 × 25 cells.
    ASSERT_EQ(geode->getNumDrawables(), 16u);
    EXPECT_EQ(scene::countTriangles(*geode), 20000u);
    osg::BoundingBox after;
    for (unsigned i = 0; i < geode->getNumDrawables(); ++i) {
        const auto* g = geode->getDrawable(i)->asGeometry();
        const osg::BoundingBox b = g->getBoundingBox();
        EXPECT_LE(b.xMax() - b.xMin(), 25.0f + 1e-5f);
        EXPECT_LE(b.yMax() - b.yMin(), 25.0f + 1e-5f);
        // The overall normal becomes per-vertex (see shapes.cpp on why).
        ASSERT_NE(g->getNormalArray(), nullptr);
        EXPECT_EQ(g->getNormalArray()->getBinding(), osg::Array::BIND_PER_VERTEX);
        EXPECT_EQ(g->getNormalArray()->getNumElements(), g->getVertexArray()->getNumElements());
        after.expandBy(b);
    }
    EXPECT_EQ(after.corner(0), before.corner(0));
    EXPECT_EQ(after.corner(7), before.corner(7));
}

TEST(MeshTiling, LeavesSmallMeshesAlone) {
    auto geode = grid(10);  // 200 triangles
    const osg::Drawable* original = geode->getDrawable(0);
    scene::tileLargeGeometries(*geode, 2048);
    ASSERT_EQ(geode->getNumDrawables(), 1u);
    EXPECT_EQ(geode->getDrawable(0), original);
}
