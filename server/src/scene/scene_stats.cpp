#include "scene/scene_stats.hpp"

#include <osg/Drawable>
#include <osg/NodeVisitor>
#include <osg/TriangleFunctor>

namespace sonarsim::scene {

namespace {
struct Counter {
    std::size_t n = 0;
    void operator()(const osg::Vec3&, const osg::Vec3&, const osg::Vec3&) { ++n; }
};

class TriangleVisitor : public osg::NodeVisitor {
public:
    TriangleVisitor() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
    void apply(osg::Drawable& drawable) override {
        osg::TriangleFunctor<Counter> f;
        drawable.accept(f);
        total += f.n;
    }
    std::size_t total = 0;
};
}  // namespace

std::size_t countTriangles(osg::Node& node) {
    TriangleVisitor v;
    node.accept(v);
    return v.total;
}

}  // namespace sonarsim::scene
