#include "scene/subdivision.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/NodeVisitor>
#include <osg/TriangleIndexFunctor>

#include "scene/mesh_tiling.hpp"

namespace sonarsim::scene {

namespace {

struct TriangleCollector {
    std::vector<std::array<unsigned, 3>>* out = nullptr;
    void operator()(unsigned a, unsigned b, unsigned c) { out->push_back({a, b, c}); }
};

class Subdivider : public osg::NodeVisitor {
public:
    explicit Subdivider(double maxEdge) : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN), maxEdge_(maxEdge) {}

    void apply(osg::Geode& geode) override {
        const osg::Matrixd toWorld = osg::computeLocalToWorld(getNodePath());
        for (unsigned i = 0; i < geode.getNumDrawables(); ++i) {
            osg::Geometry* g = geode.getDrawable(i)->asGeometry();
            if (!g) continue;
            if (osg::ref_ptr<osg::Geometry> split = subdivide(*g, toWorld)) geode.setDrawable(i, split);
        }
    }

    SubdivisionStats stats;

private:
    osg::ref_ptr<osg::Geometry> subdivide(osg::Geometry& geometry, const osg::Matrixd& toWorld) {
        const auto* vertices = dynamic_cast<const osg::Vec3Array*>(geometry.getVertexArray());
        if (!vertices) return nullptr;
        std::vector<std::array<unsigned, 3>> triangles;
        osg::TriangleIndexFunctor<TriangleCollector> collect;
        collect.out = &triangles;
        geometry.accept(collect);
        stats.trianglesBefore += static_cast<unsigned>(triangles.size());

        auto world = [&](unsigned i) { return osg::Vec3d((*vertices)[i]) * toWorld; };
        std::vector<int> cuts(triangles.size(), 1);
        bool any = false;
        for (std::size_t k = 0; k < triangles.size(); ++k) {
            const auto& t = triangles[k];
            const osg::Vec3d a = world(t[0]), b = world(t[1]), c = world(t[2]);
            const double longest = std::max({(b - a).length(), (c - b).length(), (a - c).length()});
            cuts[k] = std::max(1, static_cast<int>(std::ceil(longest / maxEdge_ - 1e-9)));
            any = any || cuts[k] > 1;
        }
        if (!any) {
            stats.trianglesAfter += static_cast<unsigned>(triangles.size());
            return nullptr;
        }

        const auto* normals = dynamic_cast<const osg::Vec3Array*>(geometry.getNormalArray());
        const bool perVertex = normals && geometry.getNormalArray()->getBinding() == osg::Array::BIND_PER_VERTEX &&
                               normals->size() == vertices->size();
        const osg::Vec3 overall = normals && !normals->empty() ? normals->front() : osg::Vec3(0, 0, 1);
        osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
        osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array(osg::Array::BIND_PER_VERTEX);
        osg::ref_ptr<osg::DrawElementsUInt> indices = new osg::DrawElementsUInt(GL_TRIANGLES);
        for (std::size_t k = 0; k < triangles.size(); ++k) {
            const auto& t = triangles[k];
            const int m = cuts[k];
            // Grid point (i, j), i + j ≤ m, at barycentric ((m − i − j), i, j) / m.
            const unsigned base = static_cast<unsigned>(v->size());
            auto at = [&](int i, int j) {
                const int row = j;
                return base + static_cast<unsigned>(row * (m + 1) - row * (row - 1) / 2 + i);
            };
            for (int j = 0; j <= m; ++j)
                for (int i = 0; i + j <= m; ++i) {
                    const float wb = float(i) / m, wc = float(j) / m, wa = 1.0f - wb - wc;
                    v->push_back((*vertices)[t[0]] * wa + (*vertices)[t[1]] * wb + (*vertices)[t[2]] * wc);
                    osg::Vec3 normal =
                        perVertex ? (*normals)[t[0]] * wa + (*normals)[t[1]] * wb + (*normals)[t[2]] * wc : overall;
                    normal.normalize();
                    n->push_back(normal);
                }
            for (int j = 0; j < m; ++j)
                for (int i = 0; i + j < m; ++i) {
                    for (unsigned corner : {at(i, j), at(i + 1, j), at(i, j + 1)}) indices->push_back(corner);
                    if (i + j + 1 < m)
                        for (unsigned corner : {at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)})
                            indices->push_back(corner);
                }
            stats.trianglesAfter += static_cast<unsigned>(m * m);
        }
        osg::ref_ptr<osg::Geometry> out = new osg::Geometry;
        out->setVertexArray(v);
        out->setNormalArray(n);
        out->addPrimitiveSet(indices);
        out->setStateSet(geometry.getStateSet());
        return out;
    }

    double maxEdge_;
};

}  // namespace

SubdivisionStats subdivideLongEdges(osg::Node& root, double maxEdge) {
    Subdivider s(maxEdge);
    root.accept(s);
    tileLargeGeometries(root);
    return s.stats;
}

}  // namespace sonarsim::scene
