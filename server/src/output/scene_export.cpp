#include "output/scene_export.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <osg/Geometry>
#include <osg/NodeVisitor>
#include <osg/TriangleIndexFunctor>
#include <osg/Uniform>

#include "output/npy_writer.hpp"

namespace sonarsim::output {

namespace {

struct Indices {
    std::vector<unsigned> triangles;
    void operator()(unsigned a, unsigned b, unsigned c) { triangles.insert(triangles.end(), {a, b, c}); }
};

// The `surface` uniform nearest the drawable (sdf_world.cpp sets it on each visual).
std::int32_t surfaceOnPath(const osg::NodePath& path) {
    for (auto node = path.rbegin(); node != path.rend(); ++node) {
        const osg::StateSet* s = (*node)->getStateSet();
        if (!s) continue;
        if (const osg::Uniform* u = s->getUniform("surface")) {
            float index = 0.0f;
            u->get(index);
            return static_cast<std::int32_t>(std::lround(index));
        }
    }
    return 0;
}

class ExportVisitor : public osg::NodeVisitor {
public:
    ExportVisitor() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
    void apply(osg::Geometry& geometry) override {
        const auto* positions = dynamic_cast<const osg::Vec3Array*>(geometry.getVertexArray());
        if (!positions) return;
        const auto* n = dynamic_cast<const osg::Vec3Array*>(geometry.getNormalArray());
        const bool perVertex = n && n->getBinding() == osg::Array::BIND_PER_VERTEX && n->size() == positions->size();
        const osg::Matrixd toWorld = osg::computeLocalToWorld(getNodePath());
        const osg::Matrixd inverse = osg::Matrixd::inverse(toWorld);  // normals go by its transpose
        const std::int32_t surface = surfaceOnPath(getNodePath());
        osg::TriangleIndexFunctor<Indices> f;
        geometry.accept(f);
        for (size_t t = 0; t + 2 < f.triangles.size(); t += 3) {
            osg::Vec3d w[3];
            for (int k = 0; k < 3; ++k) {
                w[k] = osg::Vec3d((*positions)[f.triangles[t + k]]) * toWorld;
                vertices.insert(vertices.end(), {w[k].x(), w[k].y(), w[k].z()});
            }
            const osg::Vec3d facet = (w[1] - w[0]) ^ (w[2] - w[0]);
            for (int k = 0; k < 3; ++k) {
                osg::Vec3d normal =
                    perVertex ? osg::Matrixd::transform3x3(inverse, osg::Vec3d((*n)[f.triangles[t + k]])) : facet;
                normal.normalize();
                normals.insert(normals.end(), {normal.x(), normal.y(), normal.z()});
            }
            surfaces.push_back(surface);
        }
    }
    std::vector<double> vertices, normals;
    std::vector<std::int32_t> surfaces;
};

}  // namespace

void exportTriangles(const scene::Scene& scene, const std::filesystem::path& prefix) {
    ExportVisitor v;
    scene.root->accept(v);
    const std::string n = std::to_string(v.surfaces.size());
    writeNpyArray(prefix.string() + ".triangles.npy", "<f8", "(" + n + ", 3, 3)", v.vertices.data(),
                  v.vertices.size() * sizeof(double));
    writeNpyArray(prefix.string() + ".normals.npy", "<f8", "(" + n + ", 3, 3)", v.normals.data(),
                  v.normals.size() * sizeof(double));
    writeNpyArray(prefix.string() + ".surfaces.npy", "<i4", "(" + n + ",)", v.surfaces.data(),
                  v.surfaces.size() * sizeof(std::int32_t));
    const auto orNull = [](const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(); };
    nlohmann::json surfaces = nlohmann::json::array();
    for (const auto& m : scene.surfaces)
        surfaces.push_back({{"name", m.name},
                            {"lambert_mu", orNull(m.lambertMu)},
                            {"density", orNull(m.density)},
                            {"sound_speed", orNull(m.soundSpeed)},
                            {"roughness", m.roughness}});
    const std::filesystem::path json = prefix.string() + ".surfaces.json";
    std::ofstream out(json);
    out << surfaces.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write " + json.string());
}

}  // namespace sonarsim::output
