#include "scene/mesh_tiling.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <vector>

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/NodeVisitor>
#include <osg/TriangleIndexFunctor>

namespace sonarsim::scene {

namespace {

struct TriangleCollector {
    std::vector<std::array<unsigned, 3>>* out = nullptr;
    void operator()(unsigned a, unsigned b, unsigned c) { out->push_back({a, b, c}); }
};

std::vector<osg::ref_ptr<osg::Geometry>> tile(osg::Geometry& geometry, unsigned maxTriangles) {
    const auto* vertices = dynamic_cast<const osg::Vec3Array*>(geometry.getVertexArray());
    if (!vertices) return {};
    std::vector<std::array<unsigned, 3>> triangles;
    osg::TriangleIndexFunctor<TriangleCollector> collect;
    collect.out = &triangles;
    geometry.accept(collect);
    if (triangles.size() <= maxTriangles) return {};

    const auto* normals = dynamic_cast<const osg::Vec3Array*>(geometry.getNormalArray());
    const bool perVertexNormals = normals && geometry.getNormalArray()->getBinding() == osg::Array::BIND_PER_VERTEX &&
                                  normals->size() == vertices->size();
    const bool overallNormal =
        normals && !normals->empty() && geometry.getNormalArray()->getBinding() == osg::Array::BIND_OVERALL;

    // A grid over the two longest sides of the bounding box.
    osg::BoundingBox box;
    for (const auto& v : *vertices) box.expandBy(v);
    const osg::Vec3 extent = box._max - box._min;
    int axisA = 0, axisB = 1;
    if (extent[2] > std::min(extent[0], extent[1])) (extent[0] < extent[1] ? axisA : axisB) = 2;
    const int cells = static_cast<int>(std::ceil(std::sqrt(double(triangles.size()) / maxTriangles)));
    auto cellOf = [&](const osg::Vec3& p, int axis) {
        const float t = extent[axis] > 0 ? (p[axis] - box._min[axis]) / extent[axis] : 0.0f;
        return std::min(cells - 1, static_cast<int>(t * cells));
    };

    std::vector<std::vector<std::array<unsigned, 3>>> byCell(static_cast<size_t>(cells * cells));
    for (const auto& t : triangles) {
        const osg::Vec3 centroid = ((*vertices)[t[0]] + (*vertices)[t[1]] + (*vertices)[t[2]]) / 3.0f;
        byCell[static_cast<size_t>(cellOf(centroid, axisA) * cells + cellOf(centroid, axisB))].push_back(t);
    }

    std::vector<osg::ref_ptr<osg::Geometry>> tiles;
    for (const auto& cellTriangles : byCell) {
        if (cellTriangles.empty()) continue;
        osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
        osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array(osg::Array::BIND_PER_VERTEX);
        osg::ref_ptr<osg::DrawElementsUInt> indices = new osg::DrawElementsUInt(GL_TRIANGLES);
        std::unordered_map<unsigned, unsigned> remap;
        for (const auto& t : cellTriangles)
            for (unsigned i : t) {
                auto [it, added] = remap.try_emplace(i, static_cast<unsigned>(v->size()));
                if (added) {
                    v->push_back((*vertices)[i]);
                    if (perVertexNormals)
                        n->push_back((*normals)[i]);
                    else if (overallNormal)
                        n->push_back(normals->front());
                }
                indices->push_back(it->second);
            }
        osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
        g->setVertexArray(v);
        if (!n->empty()) g->setNormalArray(n);
        g->addPrimitiveSet(indices);
        g->setStateSet(geometry.getStateSet());
        tiles.push_back(g);
    }
    return tiles;
}

class Tiler : public osg::NodeVisitor {
public:
    explicit Tiler(unsigned maxTriangles) : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN), max_(maxTriangles) {}
    void apply(osg::Geode& geode) override {
        for (unsigned i = geode.getNumDrawables(); i-- > 0;) {
            osg::Geometry* g = geode.getDrawable(i)->asGeometry();
            if (!g) continue;
            auto tiles = tile(*g, max_);
            if (tiles.empty()) continue;
            geode.removeDrawables(i, 1);
            for (auto& t : tiles) geode.addDrawable(t);
        }
    }

private:
    unsigned max_;
};

}  // namespace

void tileLargeGeometries(osg::Node& root, unsigned maxTriangles) {
    Tiler tiler(maxTriangles);
    root.accept(tiler);
}

}  // namespace sonarsim::scene
