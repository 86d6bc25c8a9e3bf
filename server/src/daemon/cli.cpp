#include "daemon/cli.hpp"

#include <iostream>
#include <map>
#include <optional>

#include <CLI/CLI.hpp>

#include "daemon/install_paths.hpp"
#include "sonar/sss/sss_config.hpp"

namespace sonarsim::daemon {

namespace {

sonar::RenderSize parseRenderSize(const std::string& text) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
        throw sonar::ConfigError("render_size: expected WIDTHxHEIGHT, got '" + text + "'");
    return {w, h};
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
    std::optional<double> fov, aperture, minRange, maxRange, soundSpeed;
    std::optional<int> beams, bins, views;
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
    app.add_option("--fov-deg", fov, "horizontal field of view, deg, 0.1..360");
    app.add_option("--aperture-deg", aperture, "vertical (true-elevation) aperture, deg, up to 120");
    app.add_option("--beams", beams, "number of beams, 1..2048");
    app.add_option("--views", views,
                   "number of views the field is rendered in (at most 120 degrees each); "
                   "default: at most 90 degrees each");
    app.add_option("--bins", bins, "number of range bins, 1..16384");
    app.add_option("--min-range", minRange, "start of the first bin, m");
    app.add_option("--max-range", maxRange, "end of the last bin, m");
    app.add_option("--sound-speed", soundSpeed, "sound speed, m/s, 1300..1800");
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
    if (first.msis) {
        // An MSIS has one beam; its width and scan are the config's.
        if (fov) throw sonar::ConfigError("--fov-deg: sonars[0] is an msis; set its beam_width_deg in the config");
        if (beams) throw sonar::ConfigError("--beams: sonars[0] is an msis, which has one beam");
        if (views) throw sonar::ConfigError("--views: sonars[0] is an msis, which renders one view");
        auto& m = *first.msis;
        if (aperture) m.apertureVertical = deg2rad(*aperture);
        if (bins) m.bins = *bins;
        if (minRange) m.minRange = *minRange;
        if (maxRange) m.maxRange = *maxRange;
        if (soundSpeed) m.soundSpeed = *soundSpeed;
        first.fls = sonar::beamConfig(m, first.fls);
    } else if (first.sss) {
        // Two channels of one beam each; their widths and tilt are the config's.
        if (fov)
            throw sonar::ConfigError("--fov-deg: sonars[0] is an sss; set its horizontal_beamwidth_deg in the config");
        if (beams) throw sonar::ConfigError("--beams: sonars[0] is an sss, which has two beams, port and starboard");
        if (views) throw sonar::ConfigError("--views: sonars[0] is an sss, which renders one view a channel");
        auto& m = *first.sss;
        if (aperture) m.verticalBeamwidth = deg2rad(*aperture);
        if (bins) m.bins = *bins;
        if (minRange) m.minRange = *minRange;
        if (maxRange) m.maxRange = *maxRange;
        if (soundSpeed) m.soundSpeed = *soundSpeed;
        first.fls = sonar::channelConfig(m, first.fls);
    } else {
        if (fov) first.fls.fovHorizontal = deg2rad(*fov);
        if (aperture) first.fls.apertureVertical = deg2rad(*aperture);
        if (beams) first.fls.beams = *beams;
        if (views) first.fls.views = *views;
        if (bins) first.fls.bins = *bins;
        if (minRange) first.fls.minRange = *minRange;
        if (maxRange) first.fls.maxRange = *maxRange;
        if (soundSpeed) first.fls.soundSpeed = *soundSpeed;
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
        const std::map<std::string, std::pair<bool, const char*>> flags{
            {"sonars[0].fov_deg", {bool(fov), "--fov-deg"}},
            {"sonars[0].aperture_deg", {bool(aperture), "--aperture-deg"}},
            {"sonars[0].beams", {bool(beams), "--beams"}},
            {"sonars[0].views", {bool(views), "--views"}},
            {"sonars[0].bins", {bool(bins), "--bins"}},
            {"sonars[0].min_range", {bool(minRange), "--min-range"}},
            {"sonars[0].max_range", {bool(maxRange), "--max-range"}},
            {"sonars[0].sound_speed", {bool(soundSpeed), "--sound-speed"}},
            {"sonars[0].render_size", {bool(renderSize), "--render-size"}},
            {"sonars[0].mount", {bool(mount), "--mount"}},
            {"vehicle_pose", {bool(pose), "--pose"}},
            {"listen", {!listen.empty(), "--listen"}}};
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
