#include "daemon/cli.hpp"

#include <algorithm>
#include <iostream>
#include <map>
#include <optional>

#include <CLI/CLI.hpp>

#include "daemon/config_fields.hpp"
#include "daemon/install_paths.hpp"
#include "sonar/sonar_kind.hpp"

namespace sonarsim::daemon {

namespace {

sonar::RenderSize parseRenderSize(const std::string& text) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
        throw sonar::ConfigError("render_size: expected WIDTHxHEIGHT, got '" + text + "'");
    return {w, h};
}

// Each key of any kind, with its help: the first kind's row, its unit and
// limits, and which kinds have it.
std::map<std::string, std::string> fieldFlagHelp() {
    std::map<std::string, std::string> help;
    std::map<std::string, std::string> kinds;
    for (const sonar::SonarKind* kind : sonar::sonarKinds()) {
        for (const auto& f : kind->fields()) {
            kinds[f.key] += (kinds[f.key].empty() ? "" : ", ") + kind->type();
            if (help.count(f.key)) continue;
            std::string h = f.description;
            if (!f.unit.empty()) h += "; " + f.unit;
            if (f.limits) h += ", " + f.limits->text();
            help[f.key] = h;
        }
    }
    for (auto& [key, h] : help) h += " (sonars[0], " + kinds[key] + ")";
    return help;
}

}  // namespace

RunConfig parseCommandLine(int argc, char** argv, int& exitCode) {
    exitCode = -1;
    CLI::App app{
        "sonarsimd: a headless sonar simulator. Renders an SDF scene from a sonar's pose "
        "and turns it into beam x bin frames.\n"
        "Without --config or --scene it uses the built-in demo (the paper's FLS experiment)."};
    app.set_version_flag("--version", std::string(SONARSIM_VERSION));

    std::optional<std::string> config, scene, gl, pose, mount, renderSize, shaderDir, exportScene, tokenFile;
    std::vector<std::string> outputs, resourcePaths, listen;
    bool once = false, allowRemote = false;

    app.add_option("--config", config, "YAML config file (see scenes/demo_fls/sonar.yaml)");
    app.add_option("--scene", scene, "SDF world or model file; overrides the config's scene");
    app.add_option("--listen", listen,
                   std::string("serve the native protocol at tcp://HOST:PORT, "
                               "serial:///dev/ttyX?baud=N or pty:///PATH (a new "
                               "pseudo-terminal, its name linked at PATH); "
                               "repeatable; default ") +
                       kDefaultListen);
    app.add_flag("--allow-remote", allowRemote, "allow --listen addresses beyond the loopback");
    app.add_option("--token-file", tokenFile,
                   "file holding a shared token that clients must send in Hello "
                   "before configuring sonars or setting poses");
    app.add_flag("--once", once, "render one frame of the first sonar, write the --out files and exit");
    app.add_option("--export-scene", exportScene,
                   "write the scene's triangles (PREFIX.triangles.npy, float64 N x 3 x 3, ENU m), "
                   "their vertex normals (PREFIX.normals.npy), surfaces (PREFIX.surfaces.npy and .json) and exit; "
                   "for tools that check the renderer, such as tests/reference/");
    app.add_option("--out", outputs,
                   "output file: .npy (float32 beams x bins, plus PATH.json metadata) "
                   "or .png (fan image); repeatable");
    app.add_option("--gl", gl,
                   "GL context: auto, egl-device, egl-surfaceless or osmesa (the last "
                   "only in sonarsimd-osmesa). auto tries a GPU device, then EGL "
                   "surfaceless, then runs sonarsimd-osmesa");
    app.add_option("--pose", pose, "vehicle pose in the world (ENU): X,Y,Z,ROLL,PITCH,YAW in m and deg");
    app.add_option("--mount", mount,
                   "first sonar's mount in the vehicle (FLU): X,Y,Z,ROLL,PITCH,YAW in m and deg; "
                   "positive pitch tilts it down");
    // A flag for every key of every sonar kind's field table, for the first sonar.
    std::map<std::string, std::optional<std::string>> fieldFlags;
    for (const auto& [key, help] : fieldFlagHelp()) app.add_option(sonar::flagOf(key), fieldFlags[key], help);
    bool configKeys = false;
    app.add_flag("--config-keys", configKeys,
                 "print every sonar kind's config keys as a Markdown table (the README's) and exit");
    app.add_option("--render-size", renderSize,
                   "render each view at WIDTHxHEIGHT pixels instead of the "
                   "automatic size");
    app.add_option("--resource-path", resourcePaths, "folder searched for model:// URIs; repeatable");
    app.add_option("--shader-dir", shaderDir, "folder holding gbuffer.vert and gbuffer.frag");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        exitCode = app.exit(e);
        return {};
    }
    if (configKeys) {
        std::cout << sonar::fieldTableMarkdown();
        exitCode = 0;
        return {};
    }

    RunConfig c;
    c.shaderDir = defaultShaderDir();
    if (config)
        loadConfigFile(*config, c);
    else if (!scene)
        loadConfigFile(demoConfigPath(), c);
    if (scene) c.scene = *scene;
    if (gl) {
        try {
            c.backend = gl::parseBackend(*gl);
        } catch (const std::invalid_argument& e) {
            throw sonar::ConfigError(std::string("--gl: ") + e.what());
        }
    }
    if (pose) c.vehiclePose = parsePose(*pose, "--pose");
    // The sonar flags set the first sonar of the config.
    auto& first = c.sonars.front();
    if (mount) first.mount = parsePose(*mount, "--mount");
    for (const auto& [key, value] : fieldFlags) {
        if (!value) continue;
        const sonar::Field* f = sonar::findField(first.kind->fields(), key);
        const std::string flag = sonar::flagOf(key);
        if (!f)
            throw sonar::ConfigError(flag + ": sonars[0] is an " + first.kind->type() + ", which has no " + key +
                                     " (see --help for the keys of each kind)");
        setField(*f, first, sonar::parseFieldText(*f, *value, flag), flag);
    }
    if (renderSize) first.fls.renderSize = parseRenderSize(*renderSize);
    for (const auto& p : resourcePaths) c.resourcePaths.emplace_back(p);
    if (shaderDir) c.shaderDir = *shaderDir;
    for (const auto& o : outputs) c.outputs.emplace_back(o);
    if (!listen.empty()) c.listen = listen;
    c.allowRemote = c.allowRemote || allowRemote;
    c.once = once;
    if (exportScene) c.exportScene = *exportScene;
    try {
        validate(c);
    } catch (const sonar::ConfigError& e) {
        // Name the flag that set a bad value, or else the file it came from.
        const std::string what = e.what();
        const std::string field = what.substr(0, what.find(':'));
        std::map<std::string, std::pair<bool, std::string>> flags{
            {"sonars[0].render_size", {bool(renderSize), "--render-size"}},
            {"sonars[0].mount", {bool(mount), "--mount"}},
            {"vehicle_pose", {bool(pose), "--pose"}},
            {"listen", {!listen.empty(), "--listen"}}};
        for (const auto& [key, value] : fieldFlags) flags["sonars[0]." + key] = {bool(value), sonar::flagOf(key)};
        const auto it = flags.find(field);
        if (it != flags.end() && it->second.first)
            throw sonar::ConfigError(it->second.second + what.substr(field.size()));
        if (what.rfind("--", 0) == 0) throw;
        const std::string file = config ? *config : demoConfigPath().string();
        throw sonar::ConfigError(file + ": " + what);
    }
    if (tokenFile) c.tokenFile = *tokenFile;
    if (!c.tokenFile.empty())
        c.token = readTokenFile(
            c.tokenFile, tokenFile ? "--token-file" : (config ? *config : demoConfigPath().string()) + ": token_file");
    if (c.allowRemote && c.token.empty())
        std::cerr << "sonarsimd: warning: remote listening allowed without a token: anyone who reaches it may "
                     "configure the sonars and set the pose (see --token-file)\n";
    return c;
}

}  // namespace sonarsim::daemon
