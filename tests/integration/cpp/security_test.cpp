// What input may make the daemon read or allocate: mesh and include URIs,
// and the files meshes refer to, confined to the scene's folder and the
// resource paths; length fields refused before their bytes are held; and the
// token file.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sonarsim/client.hpp>
#include <sonarsim/local_daemon.hpp>

#include "daemon/run_config.hpp"
#include "scene/resource_resolver.hpp"
#include "scene/scene_error.hpp"
#include "scene/sdf_world.hpp"
#include "sonarsim_protocol/framing.hpp"
#include "test_support.hpp"

namespace sonarsim {
namespace {

namespace fs = std::filesystem;
using protocol::ProtocolError;
using scene::ResourceResolver;
using scene::SceneError;

std::string errorOf(const ResourceResolver& resolver, const std::string& uri, const fs::path& base) {
    try {
        resolver.resolve(uri, base);
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

// The scene's folder holds scene/, a resource folder models/, and beside
// them a file that neither may reach.
struct Folders {
    test::TempDir dir;
    fs::path scene = dir.path() / "scene", models = dir.path() / "models", secret = dir.path() / "secret.obj";
    Folders() {
        dir.write("scene/hull.obj", "v 0 0 0\n");
        dir.write("models/wreck/meshes/hull.obj", "v 0 0 0\n");
        dir.write("secret.obj", "v 0 0 0\n");
    }
    std::string outside(const std::string& uri, const fs::path& names) const {
        return refused("mesh URI '" + uri + "'", names);
    }
    std::string refused(const std::string& what, const fs::path& names) const {
        return what + " names " + fs::weakly_canonical(names).string() +
               ", outside the folders a scene may read from: " + scene.string() + " (the SDF file's), " +
               models.string() + "; add its folder to resource_path to allow it";
    }
};

TEST(Security, MeshUrisThatLeaveTheSceneAndResourceFoldersAreRefused) {
    const Folders f;
    const ResourceResolver resolver({f.models});
    for (const std::string& uri : std::vector<std::string>{"../secret.obj", "../scene/../secret.obj", f.secret.string(),
                                                           "file://" + f.secret.string(), "model://../secret.obj"})
        EXPECT_EQ(errorOf(resolver, uri, f.scene), f.outside(uri, f.secret)) << uri;
    EXPECT_EQ(errorOf(resolver, "/etc/passwd", f.scene), f.outside("/etc/passwd", "/etc/passwd"));
    EXPECT_EQ(errorOf(resolver, "../../../../../../../../etc/passwd", f.scene),
              f.outside("../../../../../../../../etc/passwd", "/etc/passwd"));
    // Not even whether it exists is looked up.
    EXPECT_EQ(errorOf(resolver, "../nothing.obj", f.scene), f.outside("../nothing.obj", f.dir.path() / "nothing.obj"));
}

TEST(Security, MeshUrisInsideTheAllowedFoldersResolve) {
    const Folders f;
    const ResourceResolver resolver({f.models});
    EXPECT_EQ(resolver.resolve("hull.obj", f.scene), f.scene / "hull.obj");
    EXPECT_EQ(resolver.resolve("./hull.obj", f.scene), f.scene / "hull.obj");
    EXPECT_EQ(resolver.resolve("model://wreck/meshes/hull.obj", f.scene), f.models / "wreck/meshes/hull.obj");
    // A relative URI may step out of the scene's folder into a resource folder.
    EXPECT_EQ(resolver.resolve("../models/wreck/meshes/hull.obj", f.scene), f.models / "wreck/meshes/hull.obj");
    // A model that names itself: model://wreck/... from models/wreck/.
    EXPECT_EQ(ResourceResolver().resolve("model://wreck/meshes/hull.obj", f.models / "wreck"),
              f.models / "wreck" / "meshes/hull.obj");
}

TEST(Security, SymlinksAreFollowedAndTheirTargetsConfined) {
    const Folders f;
    fs::create_symlink(f.secret, f.scene / "link.obj");
    fs::create_directory_symlink(f.dir.path(), f.scene / "up");
    fs::create_symlink(f.models / "wreck/meshes/hull.obj", f.scene / "shared.obj");
    const ResourceResolver resolver({f.models});
    EXPECT_EQ(errorOf(resolver, "link.obj", f.scene), f.outside("link.obj", f.secret));
    EXPECT_EQ(errorOf(resolver, "up/secret.obj", f.scene), f.outside("up/secret.obj", f.secret));
    // Into a resource folder: allowed, and what is opened is the target
    // checked, not a link that may be pointed elsewhere since.
    EXPECT_EQ(resolver.resolve("shared.obj", f.scene), f.models / "wreck/meshes/hull.obj");
    // Without that resource folder, the same link is refused.
    EXPECT_NE(errorOf(ResourceResolver(), "shared.obj", f.scene).find("outside the folders a scene may read from"),
              std::string::npos);
}

using test::sceneError;

std::string sdfWith(const std::string& body) {
    return "<?xml version=\"1.0\"?><sdf version=\"1.9\"><world name=\"w\">" + body + "</world></sdf>";
}

// A model folder (model.config, model.sdf) with one box.
void writeModel(const test::TempDir& dir, const std::string& folder) {
    dir.write(folder + "/model.config",
              "<?xml version=\"1.0\"?><model><name>boat</name><sdf version=\"1.9\">model.sdf</sdf></model>");
    dir.write(folder + "/model.sdf",
              "<?xml version=\"1.0\"?><sdf version=\"1.9\"><model name=\"boat\"><static>true</static><link name=\"l\">"
              "<visual name=\"v\"><geometry><box><size>1 1 1</size></box></geometry></visual></link></model></sdf>");
}

TEST(Security, IncludesThatLeaveTheSceneAndResourceFoldersAreRefused) {
    const Folders f;
    writeModel(f.dir, "boat");
    const ResourceResolver resolver({f.models});
    const fs::path boat = f.dir.path() / "boat" / "model.sdf";
    // libsdformat opens a path that exists itself: refused once parsed, before it is used.
    for (const std::string& uri : {(f.dir.path() / "boat").string(), "file://" + (f.dir.path() / "boat").string()}) {
        const fs::path world = f.dir.write("scene/world.sdf", sdfWith("<include><uri>" + uri + "</uri></include>"));
        EXPECT_EQ(sceneError(world, resolver), f.refused("an <include> in " + world.string(), boat)) << uri;
    }
    // Any other file is refused before libsdformat opens it.
    const fs::path other =
        f.dir.write("scene/other.sdf", sdfWith("<include><uri>" + f.secret.string() + "</uri></include>"));
    EXPECT_EQ(sceneError(other, resolver),
              other.string() + ": " + f.refused("include URI '" + f.secret.string() + "'", f.secret));
    // A relative one it does not find from the working folder comes to the resolver.
    const fs::path relative = f.dir.write("scene/relative.sdf", sdfWith("<include><uri>../boat</uri></include>"));
    EXPECT_EQ(sceneError(relative, resolver),
              relative.string() + ": " + f.refused("include URI '../boat'", f.dir.path() / "boat"));
    // model:// is looked up in the allowed folders only: the scene's, then the resource folders.
    const fs::path world = f.dir.write("scene/world.sdf", sdfWith("<include><uri>model://boat</uri></include>"));
    EXPECT_EQ(sceneError(world, resolver), world.string() + ": include not found: 'model://boat' (tried " +
                                               (f.scene / "boat").string() + " " + (f.models / "boat").string() + ")");
    // libsdformat joins model://../boat to an allowed folder itself: refused once parsed.
    const fs::path escape = f.dir.write("scene/escape.sdf", sdfWith("<include><uri>model://../boat</uri></include>"));
    EXPECT_EQ(sceneError(escape, resolver), f.refused("an <include> in " + escape.string(), boat));
}

TEST(Security, IncludesInsideTheAllowedFoldersLoad) {
    const Folders f;
    writeModel(f.dir, "models/boat");
    writeModel(f.dir, "scene/local_boat");
    const fs::path world =
        f.dir.write("scene/world.sdf", sdfWith("<include><uri>model://boat</uri></include>"
                                               "<include><uri>local_boat</uri><name>second</name></include>"));
    EXPECT_EQ(scene::loadSdfWorld(world, ResourceResolver({f.models})).visuals, 2u);
}

// libsdformat looks a model:// URI up in its working folder, which must not
// win over the scene's folder.
TEST(Security, AModelUriIsLookedUpInTheAllowedFoldersBeforeTheWorkingFolder) {
    const Folders f;
    writeModel(f.dir, "scene/boat");
    writeModel(f.dir, "cwd/boat");
    const fs::path world = f.dir.write("scene/world.sdf", sdfWith("<include><uri>model://boat</uri></include>"));
    const fs::path before = fs::current_path();
    fs::current_path(f.dir.path() / "cwd");
    std::string error;
    std::size_t visuals = 0;
    try {
        visuals = scene::loadSdfWorld(world, ResourceResolver({f.models})).visuals;
    } catch (const SceneError& e) {
        error = e.what();
    }
    fs::current_path(before);
    EXPECT_EQ(error, "");
    EXPECT_EQ(visuals, 1u);
}

// An OBJ's material library and its textures are read through osgDB, which
// asks the same question of every file before opening it.
TEST(Security, FilesAMeshRefersToAreConfinedToo) {
    const Folders f;
    const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n";
    f.dir.write("secret.mtl", "newmtl m\nKd 1 0 0\n");
    f.dir.write("scene/ok.mtl", "newmtl m\nKd 1 0 0\n");
    f.dir.write("scene/remote.mtl", "newmtl m\nmap_Kd http://127.0.0.1:9/x.png\n");
    f.dir.write("scene/outside_texture.mtl", "newmtl m\nmap_Kd ../secret.png\n");
    f.dir.write("secret.png", "not a png");
    const ResourceResolver resolver({f.models});
    auto worldWith = [&](const std::string& mtllib) {
        f.dir.write("scene/hull.obj", "mtllib " + mtllib + "\n" + triangle);
        return f.dir.write("scene/world.sdf",
                           sdfWith("<model name=\"m\"><static>true</static><link name=\"l\"><visual name=\"v\">"
                                   "<geometry><mesh><uri>hull.obj</uri></mesh></geometry></visual></link></model>"));
    };
    const std::string mesh = (f.scene / "hull.obj").string();
    const std::string prefix = "m::l::v: mesh '" + mesh + "': ";
    auto errorEnd = [](const std::string& e) { return e.substr(e.find(": m::l::v:") + 2); };
    EXPECT_EQ(errorEnd(sceneError(worldWith("../secret.mtl"), resolver)),
              prefix + f.refused("'../secret.mtl', which mesh " + mesh + " refers to,", f.dir.path() / "secret.mtl"));
    const std::string texture = (f.scene / "../secret.png").string();  // the plugin asks for it from the OBJ's folder
    EXPECT_EQ(errorEnd(sceneError(worldWith("outside_texture.mtl"), resolver)),
              prefix + f.refused("'" + texture + "', which mesh " + mesh + " refers to,", f.dir.path() / "secret.png"));
    EXPECT_EQ(errorEnd(sceneError(worldWith("remote.mtl"), resolver)),
              prefix + "'http://127.0.0.1:9/x.png' is a remote URL; a scene reads local files only");
    EXPECT_EQ(sceneError(worldWith("ok.mtl"), resolver), "");
}

TEST(Security, AStreamLengthOverTheLimitIsRefusedFromTheHeaderAlone) {
    protocol::StreamDecoder decoder(protocol::kServerMaxPayload);
    const std::string header("SN\x01\x00\xff\xff\xff\xff", 8);
    decoder.feed(header.data(), header.size());
    try {
        decoder.next();
        FAIL() << "a 4 GiB length was taken";
    } catch (const ProtocolError& e) {
        EXPECT_EQ(e.code(), v1::ERROR_CODE_FRAME_TOO_LONG);
        EXPECT_STREQ(e.what(), "frame length 4294967295 exceeds the limit of 1048576 bytes");
        EXPECT_TRUE(e.losesSync());
    }
    EXPECT_EQ(decoder.pending(), 8u);  // nothing was reserved for it
    // One byte over the limit is refused too; the limit itself is not.
    protocol::StreamDecoder over(protocol::kServerMaxPayload), at(protocol::kServerMaxPayload);
    const std::string overHeader("SN\x01\x00\x01\x00\x10\x00", 8), atHeader("SN\x01\x00\x00\x00\x10\x00", 8);
    over.feed(overHeader.data(), 8);
    at.feed(atHeader.data(), 8);
    EXPECT_THROW(over.next(), ProtocolError);
    EXPECT_FALSE(at.next().has_value());
}

TEST(Security, ALineWithoutADelimiterIsDroppedAtItsBoundAndTheNextFrameDecodes) {
    protocol::SerialDecoder decoder(protocol::kServerMaxPayload);
    // (8 + 1 MiB + 4) bytes, plus COBS's one in 254, plus its code byte and delimiter.
    const std::size_t bound = 1048588 + 1048588 / 254 + 2;
    const std::string fill(bound, '\x01');
    decoder.feed(fill.data(), fill.size());
    EXPECT_FALSE(decoder.next().has_value());  // at the bound: still a frame, maybe
    decoder.feed("\x01", 1);
    try {
        decoder.next();
        FAIL() << "an unbounded line was buffered";
    } catch (const ProtocolError& e) {
        EXPECT_EQ(e.code(), v1::ERROR_CODE_FRAME_TOO_LONG);
        EXPECT_EQ(std::string(e.what()), "no frame delimiter within " + std::to_string(bound) + " bytes");
    }
    // The rest of the long frame is skipped up to its delimiter; then a frame decodes.
    v1::Envelope hello;
    hello.mutable_hello()->set_protocol_major(1);
    const std::string tail = std::string(1000, '\x01') + '\0' + protocol::encodeSerialFrame(hello);
    decoder.feed(tail.data(), tail.size());
    const auto payload = decoder.next();
    ASSERT_TRUE(payload);
    EXPECT_EQ(protocol::parseEnvelope(*payload).hello().protocol_major(), 1u);
}

TEST(Security, ALineFrameWhoseHeaderClaimsFourGiBIsRefused) {
    protocol::SerialDecoder decoder(protocol::kServerMaxPayload);
    const std::string frame = protocol::cobsEncode(std::string("SN\x01\x00\xff\xff\xff\xff\0\0\0\0", 12)) + '\0';
    decoder.feed(frame.data(), frame.size());
    try {
        decoder.next();
        FAIL() << "a 4 GiB length was taken";
    } catch (const ProtocolError& e) {
        EXPECT_EQ(e.code(), v1::ERROR_CODE_FRAME_TOO_LONG);
        EXPECT_STREQ(e.what(), "frame length 4294967295 exceeds the limit of 1048576 bytes");
    }
}

TEST(Security, TheTokenFileIsReadLessItsNewlineAndBadOnesAreNamed) {
    test::TempDir dir;
    EXPECT_EQ(daemon::readTokenFile(dir.write("t", "s3cret\n"), "--token-file"), "s3cret");
    EXPECT_EQ(daemon::readTokenFile(dir.write("crlf", "a b\r\n"), "--token-file"), "a b");
    auto error = [](const fs::path& file) {
        try {
            daemon::readTokenFile(file, "--token-file");
        } catch (const sonar::ConfigError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(error(dir.path() / "none"), "--token-file: cannot read " + (dir.path() / "none").string());
    EXPECT_EQ(error(dir.write("empty", "\n")), "--token-file: " + (dir.path() / "empty").string() + " is empty");
    EXPECT_EQ(error(dir.write("long", std::string(4097, 'x'))),
              "--token-file: " + (dir.path() / "long").string() + " holds more than 4096 bytes");
    EXPECT_EQ(daemon::readTokenFile(dir.write("max", std::string(4096, 'x')), "--token-file").size(), 4096u);
}

TEST(Security, AConfigFilesTokenFileIsRelativeToIt) {
    test::TempDir dir;
    daemon::RunConfig c;
    daemon::loadConfigFile(dir.write("c.yaml", "token_file: secrets/token\n"), c);
    EXPECT_EQ(c.tokenFile, dir.path() / "secrets/token");
}

TEST(Security, TheCppClientPresentsTheToken) {
    test::TempDir dir;
    const fs::path token = dir.write("token", "s3cret\n");
    LocalDaemon server(std::string(SONARSIM_BINARY_DIR) + "/sonarsimd", {"--token-file", token.string()});
    v1::SonarConfig update;
    update.set_beams(16);
    Client observer(server.url());
    try {
        observer.configure(update);
        FAIL() << "SetConfig without the token was taken";
    } catch (const ServerError& e) {
        EXPECT_EQ(e.code(), v1::ERROR_CODE_UNAUTHORIZED);
    }
    Client controller(server.url(), "test", "s3cret");
    EXPECT_EQ(controller.configure(update).beams(), 16u);
}

}  // namespace
}  // namespace sonarsim
