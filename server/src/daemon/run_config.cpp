#include "daemon/run_config.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "acoustics/decibels.hpp"
#include "acoustics/sound_speed.hpp"
#include "acoustics/sound_speed_profile.hpp"
#include "daemon/config_fields.hpp"
#include "io/endpoint.hpp"
#include "sonar/presets.hpp"
#include "sonar/sonar_kind.hpp"

namespace sonarsim::daemon {

namespace fs = std::filesystem;
using sonar::ConfigError;

namespace {

Pose poseFromRpyDeg(double x, double y, double z, double r, double p, double yaw) {
    return Pose(x, y, z, deg2rad(r), deg2rad(p), deg2rad(yaw));
}

Pose yamlPose(const YAML::Node& node, const std::string& key) {
    if (!node.IsMap()) throw ConfigError(key + ": expected {xyz: [x, y, z], rpy_deg: [roll, pitch, yaw]}");
    double v[6] = {0, 0, 0, 0, 0, 0};
    for (const auto& [name, offset] : {std::pair<const char*, int>{"xyz", 0}, {"rpy_deg", 3}}) {
        const YAML::Node seq = node[name];
        if (!seq) continue;
        if (!seq.IsSequence() || seq.size() != 3)
            throw ConfigError(key + "." + name + ": expected a list of 3 numbers");
        for (int i = 0; i < 3; ++i) v[offset + i] = scalar<double>(seq[i], key + "." + name);
    }
    for (const auto& kv : node) {
        const auto k = kv.first.as<std::string>();
        if (k != "xyz" && k != "rpy_deg") throw ConfigError(key + "." + k + ": unknown key (expected xyz, rpy_deg)");
    }
    for (double x : v)
        if (!std::isfinite(x)) throw ConfigError(key + ": must be finite (got NaN or infinity)");
    return poseFromRpyDeg(v[0], v[1], v[2], v[3], v[4], v[5]);
}

// `water.profile`: a list of [depth, speed] or of {depth, temperature, salinity}; errors name the item's line.
acoustics::SoundSpeedProfile readProfile(const YAML::Node& v, const std::string& field) {
    const char* expected = ": expected a list of [depth, speed] or of {depth, temperature, salinity}";
    if (!v.IsSequence()) throw ConfigError(field + expected);
    std::vector<acoustics::ProfilePoint> points;
    std::vector<acoustics::WaterSample> samples;
    std::vector<std::string> where;
    for (std::size_t i = 0; i < v.size(); ++i) {
        const YAML::Node& item = v[i];
        const std::string at =
            field + "[" + std::to_string(i) + "] (line " + std::to_string(item.Mark().line + 1) + ")";
        where.push_back(at);
        if (item.IsSequence() && item.size() == 2) {
            points.push_back({scalar<double>(item[0], at + " depth"), scalar<double>(item[1], at + " speed")});
        } else if (item.IsMap()) {
            acoustics::WaterSample s;
            for (const auto& kv : item) {
                const auto k = kv.first.as<std::string>();
                if (k == "depth")
                    s.depth = scalar<double>(kv.second, at + ".depth");
                else if (k == "temperature")
                    s.temperature = scalar<double>(kv.second, at + ".temperature");
                else if (k == "salinity")
                    s.salinity = scalar<double>(kv.second, at + ".salinity");
                else
                    throw ConfigError(at + "." + k + ": unknown key (expected depth, temperature, salinity)");
            }
            if (!item["depth"] || !item["temperature"])
                throw ConfigError(at + ": needs depth and temperature (salinity: 35 unless given)");
            samples.push_back(s);
        } else {
            throw ConfigError(at + expected);
        }
        if (!points.empty() && !samples.empty())
            throw ConfigError(at + ": mixes [depth, speed] points and {depth, temperature} samples; use one form");
    }
    try {
        return samples.empty() ? acoustics::SoundSpeedProfile::fromPoints(points, field, where)
                               : acoustics::SoundSpeedProfile::fromWater(samples, field, where);
    } catch (const std::invalid_argument& e) {
        throw ConfigError(e.what());
    }
}

// The keys `node` gives, into `a`; the others keep their value (a preset's, or the default).
// Files it names are relative to `base`, the config's folder.
void readAcoustics(const YAML::Node& node, const std::string& at, const fs::path& base, acoustics::AcousticConfig& a,
                   bool& soundSpeedFromWater) {
    if (!node.IsMap()) throw ConfigError(at + ": expected a map of acoustic terms");
    for (const auto& kv : node) {
        const auto key = kv.first.as<std::string>();
        const YAML::Node& v = kv.second;
        const std::string field = at + "." + key;
        if (key == "absorption")
            a.absorption = scalar<bool>(v, field);
        else if (key == "water") {
            if (!v.IsMap())
                throw ConfigError(field + ": expected {temperature, salinity, depth, ph, profile or profile_file}");
            if (v["profile"] && v["profile_file"])
                throw ConfigError(field + ": give profile or profile_file, not both");
            for (const auto& w : v) {
                const auto k = w.first.as<std::string>();
                const std::string f = field + "." + k;
                if (k == "profile")
                    a.profile = readProfile(w.second, f);
                else if (k == "profile_file") {
                    try {
                        a.profile = acoustics::readSvpFile(base / text(w.second, f));
                    } catch (const std::invalid_argument& e) {
                        throw ConfigError(f + ": " + e.what());
                    }
                } else if (k == "temperature")
                    a.water.temperature = scalar<double>(w.second, f);
                else if (k == "salinity")
                    a.water.salinity = scalar<double>(w.second, f);
                else if (k == "depth")
                    a.water.depth = scalar<double>(w.second, f);
                else if (k == "ph")
                    a.water.pH = scalar<double>(w.second, f);
                else
                    throw ConfigError(
                        f + ": unknown key (expected temperature, salinity, depth, ph, profile, profile_file)");
            }
            soundSpeedFromWater = true;
        } else if (key == "tvg") {
            try {
                a.tvg = acoustics::parseTvg(text(v, field));
            } catch (const std::invalid_argument& e) {
                throw ConfigError(field + ": " + e.what());
            }
        } else if (key == "law") {
            try {
                a.law = acoustics::parseEchoLaw(text(v, field));
            } catch (const std::invalid_argument& e) {
                throw ConfigError(field + ": " + e.what());
            }
        } else if (key == "beam_pattern")
            a.beamPattern = scalar<bool>(v, field);
        else if (key == "side_lobe_floor_db")
            a.sideLobeFloorDb = scalar<double>(v, field);
        else if (key == "pulse_length")
            a.pulseLength = scalar<double>(v, field);
        else if (key == "speckle")
            a.speckle = scalar<bool>(v, field);
        else if (key == "speckle_cell")
            a.speckleCell = scalar<double>(v, field);
        else if (key == "noise_floor_db")
            a.noiseFloorDb = scalar<double>(v, field);
        else if (key == "gain_noise_db")
            a.gainNoiseDb = scalar<double>(v, field);
        else if (key == "surface") {
            if (!v.IsMap()) throw ConfigError(field + ": expected {z, roughness, wind_speed}");
            for (const auto& w : v) {
                const auto k = w.first.as<std::string>();
                if (k == "z")
                    a.surfaceZ = scalar<double>(w.second, field + ".z");
                else if (k == "roughness")
                    a.surfaceRoughness = scalar<double>(w.second, field + ".roughness");
                else if (k == "wind_speed")
                    a.surfaceWindSpeed = scalar<double>(w.second, field + ".wind_speed");
                else
                    throw ConfigError(field + "." + k + ": unknown key (expected z, roughness, wind_speed)");
            }
        } else if (key == "seabed") {
            if (!v.IsMap()) throw ConfigError(field + ": expected {z, material, roughness}");
            auto& b = a.seabed.emplace();
            if (!v["z"]) throw ConfigError(field + ": needs z, the seabed's world height");
            for (const auto& w : v) {
                const auto k = w.first.as<std::string>();
                if (k == "z")
                    b.z = scalar<double>(w.second, field + ".z");
                else if (k == "material")
                    b.material = text(w.second, field + ".material");
                else if (k == "roughness")
                    b.roughness = scalar<double>(w.second, field + ".roughness");
                else
                    throw ConfigError(field + "." + k + ": unknown key (expected z, material, roughness)");
            }
        } else if (key == "multipath") {
            if (!v.IsMap()) throw ConfigError(field + ": expected {order}");
            for (const auto& w : v) {
                const auto k = w.first.as<std::string>();
                if (k != "order") throw ConfigError(field + "." + k + ": unknown key (expected order)");
                a.multipathOrder = scalar<int>(w.second, field + ".order");
            }
        } else if (key == "volume_scattering_db")
            a.volumeScatteringDb = scalar<double>(v, field);
        else if (key == "refraction")
            a.refraction = scalar<bool>(v, field);
        else if (key == "refraction_max_edge")
            a.refractionMaxEdge = scalar<double>(v, field);
        else
            throw ConfigError(
                field +
                ": unknown key (expected law, absorption, water, tvg, beam_pattern, "
                "side_lobe_floor_db, pulse_length, speckle, speckle_cell, noise_floor_db, "
                "gain_noise_db, surface, seabed, refraction, refraction_max_edge, multipath, volume_scattering_db)");
    }
}

// `materials: {NAME: {lambert_mu | lambert_mu_db, density, sound_speed, roughness}}`:
// a built-in's fields are changed, a new name is added.
void readMaterials(const YAML::Node& node, std::vector<acoustics::Material>& materials) {
    if (!node.IsMap()) throw ConfigError("materials: expected a map of material names to their fields");
    for (const auto& kv : node) {
        const std::string name = kv.first.as<std::string>();
        const std::string at = "materials." + name;
        if (!kv.second.IsMap()) throw ConfigError(at + ": expected {lambert_mu, density, sound_speed, roughness}");
        auto it = std::find_if(materials.begin(), materials.end(), [&](const auto& m) { return m.name == name; });
        acoustics::Material& m =
            it != materials.end() ? *it : materials.emplace_back(acoustics::Material{name, {}, {}, {}, 0.0});
        for (const auto& f : kv.second) {
            const std::string key = f.first.as<std::string>();
            const std::string field = at + "." + key;
            if (key == "lambert_mu")
                m.lambertMu = scalar<double>(f.second, field);
            else if (key == "lambert_mu_db")
                m.lambertMu = acoustics::dbToPowerRatio(scalar<double>(f.second, field));
            else if (key == "density")
                m.density = scalar<double>(f.second, field);
            else if (key == "sound_speed")
                m.soundSpeed = scalar<double>(f.second, field);
            else if (key == "roughness")
                m.roughness = scalar<double>(f.second, field);
            else
                throw ConfigError(
                    field + ": unknown key (expected lambert_mu, lambert_mu_db, density, sound_speed, roughness)");
        }
        try {
            acoustics::validate(m);
        } catch (const std::invalid_argument& e) {
            throw ConfigError(std::string("materials.") + e.what());
        }
    }
}

// The keys every sonar kind reads alike, besides its field table's.
constexpr const char* kSonarKeys[] = {"name", "type", "preset", "mount", "acoustics", "render_size"};

[[noreturn]] void refuseSonarKey(const sonar::SonarKind& kind, const std::string& key, const std::string& field) {
    std::string owners;
    for (const sonar::SonarKind* k : sonar::sonarKinds())
        if (sonar::findField(k->fields(), key)) owners += std::string(owners.empty() ? "" : " or ") + k->type();
    if (owners.empty()) throw ConfigError(field + ": unknown key");
    // Its own keys: those that not every kind has.
    const sonar::FieldTable common = sonar::commonFields();
    std::string own;
    for (const auto& f : kind.fields())
        if (!sonar::findField(common, f.key)) own += (own.empty() ? "" : ", ") + f.key;
    throw ConfigError(field + ": not a key of an " + kind.type() + " sonar but of an " + owners +
                      " one (its own keys: " + own + ")");
}

// `v` as a value of the field `f`, into `spec`; errors name `at`, the key's path.
void readField(const sonar::Field& f, const YAML::Node& v, const std::string& at, SonarSpec& spec) {
    sonar::FieldValue value;
    switch (f.type) {
        case sonar::Field::Type::Choice:
            value = text(v, at);
            break;
        case sonar::Field::Type::Seed:
            value = scalar<std::uint64_t>(v, at);
            break;
        case sonar::Field::Type::Count:
            value = double(scalar<int>(v, at));
            break;
        case sonar::Field::Type::Real:
            value = scalar<double>(v, at);
            break;
    }
    setField(f, spec, value, at);
}

SonarSpec readSonar(const YAML::Node& node, const std::string& at, const fs::path& base) {
    if (!node.IsMap()) throw ConfigError(at + ": expected a map");
    // The type first: what the other keys mean depends on it.
    const sonar::SonarKind& kind =
        node["type"] ? sonar::sonarKind(text(node["type"], at + ".type"), at + ".type") : sonar::defaultSonarKind();
    SonarSpec spec = kind.defaults();
    if (const YAML::Node preset = node["preset"])
        sonar::applyPreset(text(preset, at + ".preset"), spec, at + ".preset");
    // Without a sound_speed of its own (or its preset's), a sonar whose water is described takes Mackenzie's.
    bool soundSpeedGiven = bool(node["preset"]), soundSpeedFromWater = false;
    for (const auto& kv : node) {
        const auto key = kv.first.as<std::string>();
        const YAML::Node& v = kv.second;
        const std::string field = at + "." + key;
        if (key == "type" || key == "preset")
            continue;
        else if (key == "name")
            spec.name = text(v, field);
        else if (key == "mount")
            spec.mount = yamlPose(v, field);
        else if (key == "acoustics")
            readAcoustics(v, field, base, spec.fls.acoustics, soundSpeedFromWater);
        else if (key == "render_size") {
            if (!v.IsSequence() || v.size() != 2) throw ConfigError(field + ": expected [width, height]");
            spec.fls.renderSize = sonar::RenderSize{scalar<int>(v[0], field), scalar<int>(v[1], field)};
        } else if (const sonar::Field* f = sonar::findField(kind.fields(), key))
            readField(*f, v, field, spec);
        else
            refuseSonarKey(kind, key, field);
        soundSpeedGiven = soundSpeedGiven || key == "sound_speed";
    }
    // The speed the sonar assumes (c0): the profile's at the transducer's depth, else Mackenzie's of its water.
    if (soundSpeedFromWater && !soundSpeedGiven)
        spec.fls.soundSpeed = spec.fls.acoustics.profile
                                  ? spec.fls.acoustics.profile->speedAt(spec.fls.acoustics.water.depth)
                                  : acoustics::mackenzieSoundSpeed(spec.fls.acoustics.water);
    return spec;
}

// A key of another type's is a mistake worth naming, not a no-op.
[[noreturn]] void refuseHeadKey(const HeadKind& kind, const std::string& key, const std::string& field) {
    std::string owners;
    std::vector<std::string> all{"name", "type", "mount", "listen", "timing", "baud"};
    for (const HeadKind* k : headKinds()) {
        for (const auto& own : k->keys()) {
            if (own == key) owners += std::string(owners.empty() ? "" : " or ") + k->type();
            if (!std::count(all.begin(), all.end(), own)) all.push_back(own);
        }
    }
    if (!owners.empty()) throw ConfigError(field + ": applies to type " + owners + ", not " + kind.type());
    std::string expected;
    for (const auto& k : all) expected += (expected.empty() ? "" : ", ") + k;
    throw ConfigError(field + ": unknown key (expected " + expected + ")");
}

HeadSpec readHead(const YAML::Node& node, const std::string& at) {
    if (!node.IsMap()) throw ConfigError(at + ": expected a map");
    HeadSpec head;
    // The type first: what the other keys mean depends on it.
    head.kind = node["type"] ? &headKind(text(node["type"], at + ".type"), at + ".type") : headKinds().front();
    head.options = head.kind->defaults();
    const std::vector<std::string> own = head.kind->keys();
    for (const auto& kv : node) {
        const auto key = kv.first.as<std::string>();
        const YAML::Node& v = kv.second;
        const std::string field = at + "." + key;
        if (key == "type")
            continue;
        else if (key == "name")
            head.name = text(v, field);
        else if (key == "mount")
            head.mount = yamlPose(v, field);
        else if (key == "listen") {
            if (v.IsSequence())
                for (const auto& url : v) head.listen.push_back(text(url, field));
            else
                head.listen.push_back(text(v, field));
        } else if (key == "timing") {
            const std::string t = text(v, field);
            if (t != "realistic" && t != "fast")
                throw ConfigError(field + ": expected realistic or fast, got '" + t + "'");
            head.realisticTiming = t == "realistic";
        } else if (key == "baud")
            head.baud = scalar<unsigned>(v, field);
        else if (std::count(own.begin(), own.end(), key))
            head.kind->readKey(*head.options, key, v, field);
        else
            refuseHeadKey(*head.kind, key, field);
    }
    if (head.name.empty()) head.name = head.kind->type();
    if (head.listen.empty()) head.listen = head.kind->defaultListen();
    return head;
}

void validateHead(const HeadSpec& h, const std::string& at, bool allowRemote) {
    h.kind->validate(h, at, allowRemote);
    if (h.baud < 300 || h.baud > 4000000)
        throw ConfigError(at + ".baud: must be within [300, 4000000], got " + std::to_string(h.baud));
    if (!isFinite(h.mount)) throw ConfigError(at + ".mount: must be finite (got NaN or infinity)");
}

// A seabed names its material; once every material is known, its density
// and sound speed are copied in.
void resolveSeabeds(RunConfig& c) {
    for (std::size_t i = 0; i < c.sonars.size(); ++i) {
        auto& seabed = c.sonars[i].fls.acoustics.seabed;
        if (!seabed) continue;
        const auto it = std::find_if(c.materials.begin(), c.materials.end(),
                                     [&](const auto& m) { return m.name == seabed->material; });
        const std::string at = "sonars[" + std::to_string(i) + "].acoustics.seabed.material";
        if (it == c.materials.end()) {
            std::string names;
            for (const auto& m : c.materials) names += (names.empty() ? "" : ", ") + m.name;
            throw ConfigError(at + ": unknown material '" + seabed->material + "' (known: " + names + ")");
        }
        if (!it->density)
            throw ConfigError(at + ": '" + it->name + "' has no density and sound_speed, which its reflection needs");
        seabed->density = *it->density;
        seabed->soundSpeed = *it->soundSpeed;
    }
}

}  // namespace

void loadConfigFile(const fs::path& file, RunConfig& c) {
    YAML::Node root;
    try {
        root = YAML::LoadFile(file.string());
    } catch (const YAML::BadFile&) {
        throw ConfigError("config file not found: " + file.string());
    } catch (const YAML::Exception& e) {
        throw ConfigError(file.string() + ": invalid YAML: " + e.what());
    }
    if (!root.IsMap()) throw ConfigError(file.string() + ": expected a map at the top level");
    const fs::path base = fs::absolute(file).parent_path();
    try {
        for (const auto& kv : root) {
            const auto key = kv.first.as<std::string>();
            const YAML::Node& v = kv.second;
            if (key == "scene")
                c.scene = base / text(v, "scene");
            else if (key == "resource_path") {
                // One folder or a list of them.
                if (v.IsSequence())
                    for (const auto& p : v) c.resourcePaths.push_back(base / text(p, "resource_path"));
                else
                    c.resourcePaths.push_back(base / text(v, "resource_path"));
            } else if (key == "gl") {
                try {
                    c.backend = gl::parseBackend(text(v, "gl"));
                } catch (const std::invalid_argument& e) {
                    throw ConfigError(std::string("gl: ") + e.what());
                }
            } else if (key == "vehicle_pose")
                c.vehiclePose = yamlPose(v, "vehicle_pose");
            else if (key == "sonars") {
                if (!v.IsSequence() || v.size() == 0)
                    throw ConfigError("sonars: expected a list of one or more sonars");
                c.sonars.clear();
                for (std::size_t i = 0; i < v.size(); ++i)
                    c.sonars.push_back(readSonar(v[i], "sonars[" + std::to_string(i) + "]", base));
            } else if (key == "listen") {
                c.listen.clear();
                if (v.IsSequence())
                    for (const auto& url : v) c.listen.push_back(text(url, "listen"));
                else
                    c.listen.push_back(text(v, "listen"));
            } else if (key == "heads") {
                if (!v.IsSequence()) throw ConfigError("heads: expected a list of device heads");
                for (std::size_t i = 0; i < v.size(); ++i)
                    c.heads.push_back(readHead(v[i], "heads[" + std::to_string(i) + "]"));
            } else if (key == "materials")
                readMaterials(v, c.materials);
            else if (key == "allow_remote")
                c.allowRemote = scalar<bool>(v, "allow_remote");
            else if (key == "client_queue")
                c.clientQueue = scalar<int>(v, "client_queue");
            else if (key == "token_file")
                c.tokenFile = base / text(v, "token_file");
            else
                throw ConfigError(key +
                                  ": unknown key (expected scene, resource_path, gl, vehicle_pose, sonars, "
                                  "heads, materials, listen, allow_remote, client_queue, token_file)");
        }
        resolveSeabeds(c);
    } catch (const ConfigError& e) {
        throw ConfigError(file.string() + ": " + e.what());
    } catch (const YAML::Exception& e) {
        throw ConfigError(file.string() + ": " + e.what());
    }
}

Pose parsePose(const std::string& text, const std::string& field) {
    std::stringstream ss(text);
    std::string item;
    std::vector<double> v;
    while (std::getline(ss, item, ',')) {
        try {
            size_t used = 0;
            v.push_back(std::stod(item, &used));
            if (used != item.size()) throw std::invalid_argument(item);
        } catch (const std::exception&) {
            throw ConfigError(field + ": '" + item + "' is not a number");
        }
    }
    if (v.size() != 6) throw ConfigError(field + ": expected X,Y,Z,ROLL,PITCH,YAW (6 numbers), got '" + text + "'");
    return poseFromRpyDeg(v[0], v[1], v[2], v[3], v[4], v[5]);
}

std::string readTokenFile(const fs::path& file, const std::string& field) {
    constexpr std::size_t kMaxToken = 4096;
    std::ifstream in(file, std::ios::binary);
    if (!in) throw ConfigError(field + ": cannot read " + file.string());
    std::string token(kMaxToken + 1, '\0');
    in.read(token.data(), std::streamsize(token.size()));
    token.resize(std::size_t(in.gcount()));
    while (!token.empty() && (token.back() == '\n' || token.back() == '\r')) token.pop_back();
    if (token.empty()) throw ConfigError(field + ": " + file.string() + " is empty");
    if (token.size() > kMaxToken)
        throw ConfigError(field + ": " + file.string() + " holds more than " + std::to_string(kMaxToken) + " bytes");
    return token;
}

void validate(const RunConfig& c) {
    if (c.sonars.empty()) throw ConfigError("sonars: at least one sonar is needed");
    for (std::size_t i = 0; i < c.sonars.size(); ++i) {
        const std::string at = "sonars[" + std::to_string(i) + "]";
        try {
            sonar::validate(c.sonars[i]);
        } catch (const ConfigError& e) {
            throw ConfigError(at + "." + e.what());
        }
        if (!isFinite(c.sonars[i].mount)) throw ConfigError(at + ".mount: must be finite (got NaN or infinity)");
        if (c.sonars[i].name.empty()) throw ConfigError(at + ".name: must not be empty");
        for (std::size_t j = 0; j < i; ++j)
            if (c.sonars[j].name == c.sonars[i].name)
                throw ConfigError(at + ".name: '" + c.sonars[i].name + "' is already the name of sonars[" +
                                  std::to_string(j) + "]");
    }
    if (!isFinite(c.vehiclePose)) throw ConfigError("vehicle_pose: must be finite (got NaN or infinity)");
    if (c.scene.empty()) throw ConfigError("scene: no scene file given");
    if (c.listen.empty() && !c.once) throw ConfigError("listen: no address to serve on");
    for (const auto& url : c.listen) {
        io::Endpoint endpoint;
        try {
            endpoint = io::parseEndpoint(url);
        } catch (const std::invalid_argument& e) {
            throw ConfigError(std::string("listen: ") + e.what());
        }
        if (endpoint.kind == io::Endpoint::Kind::Udp)
            throw ConfigError("listen: " + url + ": the native protocol is served on tcp://, serial:// and pty://");
        checkReach(endpoint, url, c.allowRemote, "listen");
    }
    for (std::size_t i = 0; i < c.heads.size(); ++i)
        validateHead(c.heads[i], "heads[" + std::to_string(i) + "]", c.allowRemote);
    if (c.clientQueue < 1 || c.clientQueue > 1024)
        throw ConfigError("client_queue: must be within [1, 1024], got " + std::to_string(c.clientQueue));
    for (const auto& out : c.outputs) {
        const auto ext = out.extension();
        if (ext != ".npy" && ext != ".png")
            throw ConfigError("--out " + out.string() + ": the extension must be .npy or .png");
    }
}

}  // namespace sonarsim::daemon
