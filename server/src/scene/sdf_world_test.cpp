// SDF worlds: shapes, composed poses, mesh formats and URIs, and bad input.
// Meshes on the real renderer are in tests/integration/cpp/sdf_world_render_test.cpp.
#include <cmath>

#include <gtest/gtest.h>
#include <osg/MatrixTransform>
#include <osg/NodeVisitor>
#include <osgDB/WriteFile>

#include "scene/mesh_loader.hpp"
#include "scene/scene_error.hpp"
#include "test_support.hpp"

using namespace sonarsim;
using namespace sonarsim::test;
namespace fs = std::filesystem;

namespace {

osg::MatrixTransform* findTransform(osg::Node& root, const std::string& name) {
    struct Finder : osg::NodeVisitor {
        std::string name;
        osg::MatrixTransform* found = nullptr;
        Finder() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
        void apply(osg::MatrixTransform& t) override {
            if (t.getName() == name) found = &t;
            traverse(t);
        }
    } f;
    f.name = name;
    root.accept(f);
    return f.found;
}

std::string meshVisual(const std::string& name, const std::string& pose, const std::string& uri, double scale = 1) {
    const std::string s = std::to_string(scale);
    return "<model name=\"" + name + "\"><static>true</static><pose>" + pose +
           "</pose><link name=\"link\"><visual name=\"visual\"><geometry><mesh><uri>" + uri + "</uri><scale>" + s +
           " " + s + " " + s + "</scale></mesh></geometry></visual></link></model>";
}

using test::sceneError;

}  // namespace

TEST(SdfWorld, ComposesModelLinkAndVisualPoses) {
    // outer at (5, 20, -12) yawed 90°; inner model +1 x; link +1 z; visual +2 y.
    // World position = (5, 20, -12) + Rz(90°)·(1, 2, 1) = (3, 21, -11).
    TempDir dir;
    const auto file = dir.write("w.sdf", world(R"(
      <model name="outer"><static>true</static><pose>5 20 -12 0 0 1.5707963267948966</pose>
        <model name="inner"><pose>1 0 0 0 0 0</pose>
          <link name="link"><pose>0 0 1 0 0 0</pose>
            <visual name="visual"><pose>0 2 0 0 0 0</pose><geometry><box><size>1 2 3</size></box></geometry></visual>
          </link>
        </model>
      </model>)"));
    const auto s = scene::loadSdfWorld(file, scene::ResourceResolver());
    EXPECT_EQ(s.visuals, 1u);
    osg::MatrixTransform* t = findTransform(*s.root, "outer::inner::link::visual");
    ASSERT_NE(t, nullptr);
    const osg::Vec3d p = t->getMatrix().getTrans();
    EXPECT_NEAR(p.x(), 3, 1e-9);
    EXPECT_NEAR(p.y(), 21, 1e-9);
    EXPECT_NEAR(p.z(), -11, 1e-9);
    const osg::Vec3d xAxis = osg::Vec3d(1, 0, 0) * t->getMatrix() - p;
    EXPECT_NEAR(xAxis.y(), 1, 1e-9);  // body x points north after a 90° yaw
}

TEST(SdfWorld, LoadsEveryPrimitiveShape) {
    TempDir dir;
    const auto file = dir.write(
        "w.sdf", world(model("b", "0 0 0 0 0 0", "<box><size>1 1 1</size></box>") +
                       model("c", "3 0 0 0 0 0", "<cylinder><radius>0.5</radius><length>2</length></cylinder>") +
                       model("s", "6 0 0 0 0 0", "<sphere><radius>0.5</radius></sphere>") +
                       model("p", "0 0 -1 0 0 0", "<plane><normal>0 0 1</normal><size>10 10</size></plane>")));
    const auto s = scene::loadSdfWorld(file, scene::ResourceResolver());
    EXPECT_EQ(s.visuals, 4u);
    EXPECT_GT(s.triangles, 12u + 2u);
}

TEST(SdfWorld, ResolvesRelativeFileAndModelUrisAndReadsEveryMeshFormat) {
    TempDir dir;
    const fs::path meshes = dir.path() / "models" / "cubes" / "meshes";
    fs::create_directories(meshes);
    for (const char* ext : {"obj", "stl", "ply", "dae"})
        fs::copy_file(dataDir() / "meshes" / (std::string("cube.") + ext), meshes / (std::string("cube.") + ext));
    // osgt is OSG's own format: write one from the obj.
    ASSERT_TRUE(osgDB::writeNodeFile(*scene::loadMesh(dataDir() / "meshes" / "cube.obj",
                                                      [](const fs::path&, const std::string&) { return std::nullopt; }),
                                     (meshes / "cube.osgt").string()));
    const auto file =
        dir.write("worlds/w.sdf", world(meshVisual("rel", "0 0 0 0 0 0", "../models/cubes/meshes/cube.obj") +
                                        meshVisual("abs", "2 0 0 0 0 0", "file://" + (meshes / "cube.stl").string()) +
                                        meshVisual("model", "4 0 0 0 0 0", "model://cubes/meshes/cube.ply") +
                                        meshVisual("dae", "6 0 0 0 0 0", "model://cubes/meshes/cube.dae") +
                                        meshVisual("osgt", "8 0 0 0 0 0", (meshes / "cube.osgt").string())));
    const auto s = scene::loadSdfWorld(file, scene::ResourceResolver({dir.path() / "models"}));
    EXPECT_EQ(s.visuals, 5u);
    EXPECT_EQ(s.triangles, 5u * 12u);
}

TEST(SdfWorld, AMissingSceneFileIsNamed) {
    EXPECT_NE(sceneError("/nonexistent/world.sdf").find("scene file not found: /nonexistent/world.sdf"),
              std::string::npos);
}

TEST(SdfWorld, MalformedSdfNamesTheFile) {
    TempDir dir;
    const auto file = dir.write("bad.sdf", "<sdf version=\"1.9\"><world name=\"w\"><model name=\"m\">");
    const std::string e = sceneError(file);
    EXPECT_NE(e.find(file.string()), std::string::npos) << e;
    EXPECT_NE(e.find("invalid SDF"), std::string::npos) << e;
}

// Found by the sdf_world fuzzer: libsdformat 12 lets std::stoi's exception out of Root::Load.

TEST(SdfWorld, AVersionThatIsNotANumberIsASceneError) {
    TempDir dir;
    const auto file = dir.write("bad.sdf", "<sdf version=\"1.,9\"><world name=\"w\"/></sdf>");
    EXPECT_EQ(sceneError(file), file.string() +
                                    ": invalid SDF: libsdformat threw stoi (libsdformat 12 does for an "
                                    "<sdf version> that is not a number, such as \"1.,9\")");
}

TEST(SdfWorld, AMissingMeshNamesTheUriTheVisualAndWhereItLooked) {
    TempDir dir;
    const auto file = dir.write("w.sdf", world(meshVisual("wreck", "0 0 0 0 0 0", "model://wreck/hull.dae")));
    const std::string e = sceneError(file, scene::ResourceResolver({"/opt/models"}));
    EXPECT_NE(e.find("mesh not found: 'model://wreck/hull.dae'"), std::string::npos) << e;
    EXPECT_NE(e.find("wreck::link::visual"), std::string::npos) << e;
    EXPECT_NE(e.find("/opt/models/wreck/hull.dae"), std::string::npos) << e;
}

TEST(SdfWorld, AnUnreadableMeshIsNamed) {
    TempDir dir;
    fs::copy_file(dataDir() / "meshes" / "broken.stl", dir.path() / "broken.stl");
    const auto file = dir.write("w.sdf", world(meshVisual("m", "0 0 0 0 0 0", "broken.stl")));
    const std::string e = sceneError(file);
    EXPECT_NE(e.find("broken.stl' could not be read by osgDB"), std::string::npos) << e;
}

TEST(SdfWorld, RemoteUrisAreRefused) {
    TempDir dir;
    const auto file = dir.write("w.sdf", world(meshVisual("m", "0 0 0 0 0 0", "https://example.org/m.dae")));
    EXPECT_NE(sceneError(file).find("only file://, model:// and plain paths"), std::string::npos);
}

TEST(SdfWorld, AReflectivityOutsideZeroToOneNamesTheVisual) {
    TempDir dir;
    const auto file = dir.write("w.sdf", world(model("shiny", "0 0 0 0 0 0", "<box><size>1 1 1</size></box>", 1.5)));
    const std::string e = sceneError(file);
    EXPECT_NE(e.find("shiny::link::visual: sonarsim:reflectivity must be within [0, 1], got 1.5"), std::string::npos)
        << e;
}

TEST(SdfWorld, ANonNumericReflectivityNamesTheVisual) {
    TempDir dir;
    const std::string visual =
        "<model name=\"m\"><static>true</static><link name=\"l\"><visual name=\"v\"><geometry>"
        "<box><size>1 1 1</size></box></geometry><sonarsim:reflectivity>shiny"
        "</sonarsim:reflectivity></visual></link></model>";
    const std::string e = sceneError(dir.write("w.sdf", world(visual)));
    EXPECT_NE(e.find("m::l::v: sonarsim:reflectivity must be a number, got 'shiny'"), std::string::npos) << e;
}

TEST(SdfWorld, AnUnsupportedGeometryNamesTheVisual) {
    TempDir dir;
    const auto file = dir.write(
        "w.sdf", world(model("pill", "0 0 0 0 0 0", "<capsule><radius>1</radius><length>2</length></capsule>")));
    EXPECT_NE(sceneError(file).find("pill::link::visual: unsupported geometry"), std::string::npos);
}

namespace {
// A box visual named `visual` with `extra` elements (material tags) inside it.
std::string taggedBox(const std::string& model, const std::string& visual, const std::string& extra) {
    return "<model name=\"" + model + "\"><static>true</static><link name=\"l\"><visual name=\"" + visual +
           "\"><geometry><box><size>1 1 1</size></box></geometry>" + extra + "</visual></link></model>";
}
}  // namespace

TEST(SdfWorld, EachVisualFindsItsMaterialInOrderAndOnlyUsedOnesAreKept) {
    TempDir dir;
    const auto file =
        dir.write("w.sdf", world(taggedBox("a", "v", "<sonarsim:material>steel</sonarsim:material>") +
                                 // the explicit tag wins over the name
                                 taggedBox("b", "sand_patch", "<sonarsim:material>concrete</sonarsim:material>") +
                                 taggedBox("c", "v", "<sonarsim:reflectivity>0.5</sonarsim:reflectivity>") +
                                 taggedBox("d", "v",
                                           "<material><script><uri>file://media/materials/scripts/gazebo.material</"
                                           "uri><name>Gazebo/Sand</name></script></material>") +
                                 taggedBox("e", "Rock_01", "") + taggedBox("f", "hull", "") +
                                 taggedBox("g", "other", "<sonarsim:material>steel</sonarsim:material>")));
    const auto s = scene::loadSdfWorld(file, scene::ResourceResolver());
    std::vector<std::string> names;
    for (const auto& m : s.surfaces) names.push_back(m.name);
    // Steel twice, one entry; silt, mud, gravel: in no visual, not kept.
    EXPECT_EQ(names,
              (std::vector<std::string>{"steel", "concrete", "reflectivity 0.500000", "sand", "rock", "default"}));
    EXPECT_EQ(s.surfaces[2].lambertMu, 0.5);
    EXPECT_EQ(s.surfaces[5].lambertMu, scene::kDefaultReflectivity);
    EXPECT_FALSE(s.surfaces[0].lambertMu);  // steel's diffuse part is R²
    // A table of the config's own.
    const std::vector<acoustics::Material> own{{"hull", 0.01, std::nullopt, std::nullopt, 0.0}};
    EXPECT_EQ(scene::loadSdfWorld(dir.write("h.sdf", world(taggedBox("f", "hull", ""))), scene::ResourceResolver(), own)
                  .surfaces.at(0)
                  .name,
              "hull");
}

TEST(SdfWorld, AnUnknownMaterialNamesTheVisualAndTheKnownOnes) {
    TempDir dir;
    const auto file = dir.write("w.sdf", world(taggedBox("m", "v", "<sonarsim:material>cheese</sonarsim:material>")));
    EXPECT_NE(sceneError(file).find("m::l::v: sonarsim:material 'cheese' is not a material (known: sand, silt, mud, "
                                    "gravel, rock, steel, concrete)"),
              std::string::npos)
        << sceneError(file);
}
