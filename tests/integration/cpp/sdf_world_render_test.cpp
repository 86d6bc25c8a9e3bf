// SDF worlds' meshes on the real renderer: a scaled mesh where its composed
// pose puts it, and every mesh format with true normals.
#include <cmath>

#include <gtest/gtest.h>
#include <osg/MatrixTransform>
#include <osg/NodeVisitor>
#include <osgDB/WriteFile>

#include "render_support.hpp"
#include "scene/mesh_loader.hpp"
#include "scene/scene_error.hpp"

using namespace sonarsim;
using namespace sonarsim::test;
namespace fs = std::filesystem;

namespace {

std::string meshVisual(const std::string& name, const std::string& pose, const std::string& uri, double scale = 1) {
    const std::string s = std::to_string(scale);
    return "<model name=\"" + name + "\"><static>true</static><pose>" + pose +
           "</pose><link name=\"link\"><visual name=\"visual\"><geometry><mesh><uri>" + uri + "</uri><scale>" + s +
           " " + s + " " + s + "</scale></mesh></geometry></visual></link></model>";
}

using test::sceneError;

}  // namespace

TEST(SdfWorldRender, AScaledMeshRendersAtItsComposedPose) {
    // A unit cube scaled ×2 at x = 10.05: its front face is 9.05 m from the
    // sonar, in the middle of bin 90 (9.0–9.1 m).
    TempDir dir;
    fs::copy_file(dataDir() / "meshes" / "cube.obj", dir.path() / "cube.obj");
    const auto file = dir.write("w.sdf", world(meshVisual("cube", "10.05 0 0 0 0 0", "cube.obj", 2)));
    const auto sceneGraph = scene::loadSdfWorld(file, scene::ResourceResolver());
    sonar::FlsConfig c;
    c.fovHorizontal = c.apertureVertical = deg2rad(4);
    c.beams = 1;
    c.minRange = 0;
    c.maxRange = 20;
    c.bins = 200;  // 0.1 m bins
    sonar::FlsPipeline pipeline(context(), sceneGraph, daemon::defaultShaderDir(), c);
    const auto frame = pipeline.ping(Pose(), 0);
    int first = -1;
    for (int k = 0; k < 200 && first < 0; ++k)
        if (frame.data[static_cast<size_t>(k)] > 0) first = k;
    EXPECT_EQ(first, 90);
    EXPECT_GT(frame.data[90], 0.99 * beamEnergy(frame, 0));
}

TEST(SdfWorldRender, EveryMeshFormatRendersWithTrueNormals) {
    // A cube 2 m wide whose face is 9.05 m ahead fills a 4° × 4° beam; the
    // face is normal to x, so cos ψ = cos θ cos φ and the beam returns
    // μ (sin φ1 − sin φ0)(θh + sin 2θh / 2) = 2 sin 2° (2° + sin 4° / 2) in rad.
    // The DAE and PLY files carry no normals: they must not be shaded with
    // whatever normal the previous mesh left in GL.
    TempDir dir;
    sonar::FlsConfig c;
    c.fovHorizontal = c.apertureVertical = deg2rad(4);
    c.beams = 1;
    c.minRange = 0;
    c.maxRange = 20;
    const double half = deg2rad(2);
    const double expected = 2 * std::sin(half) * (half + std::sin(2 * half) / 2);
    for (const char* ext : {"obj", "stl", "dae", "ply", "obj"}) {
        const std::string mesh = std::string("cube.") + ext;
        if (!fs::exists(dir.path() / mesh)) fs::copy_file(dataDir() / "meshes" / mesh, dir.path() / mesh);
        const auto file =
            dir.write(std::string("w_") + ext + ".sdf", world(meshVisual("cube", "10.05 0 0 0 0 0", mesh, 2)));
        const auto sceneGraph = scene::loadSdfWorld(file, scene::ResourceResolver());
        sonar::FlsPipeline pipeline(context(), sceneGraph, daemon::defaultShaderDir(), c);
        EXPECT_NEAR(beamEnergy(pipeline.ping(Pose(), 0), 0) / expected, 1.0, 0.01) << mesh;
    }
}
