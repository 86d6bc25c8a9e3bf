#include "daemon/cli.hpp"

#include <CLI/CLI.hpp>

#include <map>
#include <optional>

#include "daemon/install_paths.hpp"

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

    std::optional<std::string> config, scene, gl, pose, mount, renderSize, shaderDir;
    std::optional<double> fov, aperture, minRange, maxRange, soundSpeed;
    std::optional<int> beams, bins;
    std::vector<std::string> outputs, resourcePaths;
    bool once = false;

    app.add_option("--config", config, "YAML config file (see scenes/demo_fls/sonar.yaml)");
    app.add_option("--scene", scene, "SDF world or model file; overrides the config's scene");
    app.add_flag("--once", once, "render one frame, write the --out files and exit");
    app.add_option("--out", outputs, "output file: .npy (float32 beams x bins, plus PATH.json metadata) "
                                     "or .png (fan image); repeatable");
    app.add_option("--gl", gl, "GL context: auto, egl-device, egl-surfaceless or osmesa (the last "
                               "only in sonarsimd-osmesa). auto tries a GPU device, then EGL "
                               "surfaceless, then runs sonarsimd-osmesa");
    app.add_option("--pose", pose, "vehicle pose in the world (ENU): X,Y,Z,ROLL,PITCH,YAW in m and deg");
    app.add_option("--mount", mount, "sonar mount in the vehicle (FLU): X,Y,Z,ROLL,PITCH,YAW in m and deg; "
                                     "positive pitch tilts it down");
    app.add_option("--fov-deg", fov, "horizontal field of view, deg, 0.1..360");
    app.add_option("--aperture-deg", aperture, "vertical (true-elevation) aperture, deg, up to 120");
    app.add_option("--beams", beams, "number of beams, 1..2048");
    app.add_option("--bins", bins, "number of range bins, 1..16384");
    app.add_option("--min-range", minRange, "start of the first bin, m");
    app.add_option("--max-range", maxRange, "end of the last bin, m");
    app.add_option("--sound-speed", soundSpeed, "sound speed, m/s, 1300..1800");
    app.add_option("--render-size", renderSize, "render each view at WIDTHxHEIGHT pixels instead of the "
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
    if (config) loadConfigFile(*config, c);
    else if (!scene) loadConfigFile(demoConfigPath(), c);
    if (scene) c.scene = *scene;
    if (gl) {
        try {
            c.backend = gl::parseBackend(*gl);
        } catch (const std::invalid_argument& e) {
            throw sonar::ConfigError(std::string("--gl: ") + e.what());
        }
    }
    if (pose) c.vehiclePose = parsePose(*pose, "--pose");
    if (mount) c.mountPose = parsePose(*mount, "--mount");
    if (fov) c.sonar.fovHorizontal = deg2rad(*fov);
    if (aperture) c.sonar.apertureVertical = deg2rad(*aperture);
    if (beams) c.sonar.beams = *beams;
    if (bins) c.sonar.bins = *bins;
    if (minRange) c.sonar.minRange = *minRange;
    if (maxRange) c.sonar.maxRange = *maxRange;
    if (soundSpeed) c.sonar.soundSpeed = *soundSpeed;
    if (renderSize) c.sonar.renderSize = parseRenderSize(*renderSize);
    for (const auto& p : resourcePaths) c.resourcePaths.emplace_back(p);
    if (shaderDir) c.shaderDir = *shaderDir;
    for (const auto& o : outputs) c.outputs.emplace_back(o);
    c.once = once;
    try {
        validate(c);
    } catch (const sonar::ConfigError& e) {
        // A bad value that no flag overrode came from the config file: say which.
        const std::string field = std::string(e.what()).substr(0, std::string(e.what()).find(':'));
        const std::map<std::string, bool> fromFlag{
            {"fov_deg", bool(fov)},         {"aperture_deg", bool(aperture)}, {"beams", bool(beams)},
            {"bins", bool(bins)},           {"min_range", bool(minRange)},    {"max_range", bool(maxRange)},
            {"sound_speed", bool(soundSpeed)}, {"render_size", bool(renderSize)}};
        const auto it = fromFlag.find(field);
        if (it != fromFlag.end() && !it->second) {
            const std::string file = config ? *config : demoConfigPath().string();
            throw sonar::ConfigError(file + ": sonar." + e.what());
        }
        throw;
    }
    return c;
}

}  // namespace sonarsim::daemon
