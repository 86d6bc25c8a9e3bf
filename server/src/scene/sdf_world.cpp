#include "scene/sdf_world.hpp"

#include <cctype>
#include <sstream>

#include <osg/MatrixTransform>
#include <osg/Uniform>
#include <sdf/Box.hh>
#include <sdf/Cylinder.hh>
#include <sdf/Geometry.hh>
#include <sdf/InterfaceElements.hh>
#include <sdf/Link.hh>
#include <sdf/Material.hh>
#include <sdf/Mesh.hh>
#include <sdf/Model.hh>
#include <sdf/ParserConfig.hh>
#include <sdf/Plane.hh>
#include <sdf/Root.hh>
#include <sdf/Sphere.hh>
#include <sdf/Visual.hh>
#include <sdf/World.hh>

#include "geometry/osg_pose.hpp"
#include "scene/mesh_loader.hpp"
#include "scene/scene_error.hpp"
#include "scene/scene_stats.hpp"
#include "scene/shapes.hpp"

namespace sonarsim::scene {

namespace fs = std::filesystem;

namespace {

std::string errorsText(const sdf::Errors& errors) {
    std::ostringstream os;
    for (const auto& e : errors) os << "\n  " << e.Message();
    return os.str();
}

template <typename T>
Pose resolvedPose(const T& element, const std::string& context) {
    Pose pose;
    const sdf::Errors errors = element.SemanticPose().Resolve(pose);
    if (!errors.empty()) throw SceneError(context + ": cannot resolve pose:" + errorsText(errors));
    return pose;
}

class WorldBuilder {
public:
    WorldBuilder(const fs::path& file, const ResourceResolver& resolver,
                 const std::vector<acoustics::Material>& materials)
        : file_(file), resolver_(resolver), materials_(materials) {}

    void addModel(const sdf::Model& model, const Pose& parent, const std::string& scope) {
        const std::string name = scope + model.Name();
        const Pose modelPose = parent * resolvedPose(model, where(name));
        for (uint64_t i = 0; i < model.ModelCount(); ++i) addModel(*model.ModelByIndex(i), modelPose, name + "::");
        for (uint64_t i = 0; i < model.LinkCount(); ++i) {
            const sdf::Link& link = *model.LinkByIndex(i);
            const std::string linkName = name + "::" + link.Name();
            const Pose linkPose = modelPose * resolvedPose(link, where(linkName));
            for (uint64_t j = 0; j < link.VisualCount(); ++j) {
                const sdf::Visual& visual = *link.VisualByIndex(j);
                const std::string visualName = linkName + "::" + visual.Name();
                addVisual(visual, linkPose * resolvedPose(visual, where(visualName)), visualName);
            }
        }
    }

    Scene finish() {
        scene_.triangles = countTriangles(*scene_.root);
        return scene_;
    }

private:
    std::string where(const std::string& name) const { return file_.string() + ": " + name; }

    void addVisual(const sdf::Visual& visual, const Pose& pose, const std::string& name) {
        osg::ref_ptr<osg::Node> shape = makeShape(*visual.Geom(), name);
        if (!shape) return;
        osg::ref_ptr<osg::MatrixTransform> xf = new osg::MatrixTransform(toOsgMatrix(pose));
        xf->setName(name);
        xf->addChild(shape);
        xf->getOrCreateStateSet()->addUniform(new osg::Uniform("surface", static_cast<float>(surfaceOf(visual, name))));
        scene_.root->addChild(xf);
        ++scene_.visuals;
    }

    // The index in scene_.surfaces of the visual's surface, added on first use.
    std::size_t surfaceOf(const sdf::Visual& visual, const std::string& name) {
        acoustics::Material m;
        sdf::ElementPtr e = visual.Element();
        if (e && e->HasElement("sonarsim:material")) {
            const std::string wanted = e->GetElement("sonarsim:material")->GetValue()->GetAsString();
            const acoustics::Material* found = materialNamed(wanted);
            if (!found) {
                std::string known;
                for (const auto& k : materials_) known += (known.empty() ? "" : ", ") + k.name;
                throw SceneError(where(name) + ": sonarsim:material '" + wanted +
                                 "' is not a material (known: " + known + ")");
            }
            m = *found;
        } else if (e && e->HasElement("sonarsim:reflectivity")) {
            const double mu = reflectivity(visual, name);
            m = acoustics::Material{"reflectivity " + std::to_string(mu), mu, std::nullopt, std::nullopt, 0.0};
        } else if (const acoustics::Material* named =
                       materialInWords(visual.Material() ? visual.Material()->ScriptName() : "");
                   named) {
            m = *named;
        } else if (const acoustics::Material* fromName = materialInWords(visual.Name()); fromName) {
            m = *fromName;
        } else {
            m = acoustics::Material{"default", kDefaultReflectivity, std::nullopt, std::nullopt, 0.0};
        }
        for (std::size_t i = 0; i < scene_.surfaces.size(); ++i)
            if (scene_.surfaces[i].name == m.name) return i;
        scene_.surfaces.push_back(m);
        return scene_.surfaces.size() - 1;
    }

    const acoustics::Material* materialNamed(const std::string& name) const {
        for (const auto& m : materials_)
            if (m.name == name) return &m;
        return nullptr;
    }

    // The first word of `text` (split at anything not a letter or digit, any case) that names a material.
    const acoustics::Material* materialInWords(const std::string& text) const {
        std::string word;
        for (std::size_t i = 0; i <= text.size(); ++i) {
            const char c = i < text.size() ? text[i] : ' ';
            if (std::isalnum(static_cast<unsigned char>(c))) {
                word += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
                continue;
            }
            if (const acoustics::Material* m = word.empty() ? nullptr : materialNamed(word)) return m;
            word.clear();
        }
        return nullptr;
    }

    double reflectivity(const sdf::Visual& visual, const std::string& name) const {
        sdf::ElementPtr e = visual.Element();
        // Read the text: sdformat's Get<double>() turns "shiny" into 0 with a warning.
        const std::string text = e->GetElement("sonarsim:reflectivity")->GetValue()->GetAsString();
        double value = 0;
        try {
            size_t used = 0;
            value = std::stod(text, &used);
            if (text.find_first_not_of(" \t\n", used) != std::string::npos) throw std::invalid_argument(text);
        } catch (const std::exception&) {
            throw SceneError(where(name) + ": sonarsim:reflectivity must be a number, got '" + text + "'");
        }
        if (!(value >= 0.0 && value <= 1.0))
            throw SceneError(where(name) + ": sonarsim:reflectivity must be within [0, 1], got " + text);
        return value;
    }

    osg::ref_ptr<osg::Node> makeShape(const sdf::Geometry& geom, const std::string& name) {
        switch (geom.Type()) {
            case sdf::GeometryType::BOX:
                return makeBox(geom.BoxShape()->Size());
            case sdf::GeometryType::CYLINDER:
                return makeCylinder(geom.CylinderShape()->Radius(), geom.CylinderShape()->Length());
            case sdf::GeometryType::SPHERE:
                return makeSphere(geom.SphereShape()->Radius());
            case sdf::GeometryType::PLANE: {
                const sdf::Plane& p = *geom.PlaneShape();
                return makePlane(p.Normal(), p.Size().X(), p.Size().Y());
            }
            case sdf::GeometryType::MESH:
                return makeMesh(*geom.MeshShape(), name);
            case sdf::GeometryType::EMPTY:
                return nullptr;
            default:
                throw SceneError(where(name) +
                                 ": unsupported geometry (supported: box, cylinder, sphere, plane, mesh)");
        }
    }

    osg::ref_ptr<osg::Node> makeMesh(const sdf::Mesh& mesh, const std::string& name) {
        const fs::path base = mesh.FilePath().empty() ? file_.parent_path() : fs::path(mesh.FilePath()).parent_path();
        fs::path path;
        try {
            path = resolver_.resolve(mesh.Uri(), base);
        } catch (const SceneError& e) {
            throw SceneError(where(name) + ": " + e.what());
        }
        osg::ref_ptr<osg::MatrixTransform> scale =
            new osg::MatrixTransform(osg::Matrixd::scale(mesh.Scale().X(), mesh.Scale().Y(), mesh.Scale().Z()));
        // By value: the mesh's nodes may keep it past this scene's loading.
        FileGuard mayRead = [resolver = resolver_, base, path](const fs::path& file, const std::string& asked) {
            return resolver.refusal(file, base, "'" + asked + "', which mesh " + path.string() + " refers to,");
        };
        try {
            scale->addChild(loadMesh(path, std::move(mayRead)));
        } catch (const SceneError& e) {
            throw SceneError(where(name) + ": " + e.what());
        }
        return scale;
    }

    fs::path file_;
    const ResourceResolver& resolver_;
    const std::vector<acoustics::Material>& materials_;
    Scene scene_{new osg::Group, 0, 0, {}};
};

// Every file libsdformat read for <include>s, each of which must lie in the
// folder of the file that includes it or on the search path. libsdformat
// opens an .sdf or .world file itself (no callback sees it first), so
// these are checked once parsed, before anything of them is used.
void confineIncludes(const sdf::ElementPtr& element, const fs::path& includer, const ResourceResolver& resolver) {
    // An element libsdformat made itself names no file it read ("<data-string>", or nothing).
    const fs::path named(element->FilePath());
    std::error_code ec;
    const fs::path file = named.empty() || named == includer || !fs::is_regular_file(named, ec) ? includer : named;
    if (file != includer)
        if (const auto why =
                resolver.refusal(file, fs::absolute(includer).parent_path(), "an <include> in " + includer.string()))
            throw SceneError(*why);
    for (sdf::ElementPtr child = element->GetFirstElement(); child; child = child->GetNextElement())
        confineIncludes(child, file, resolver);
}

// How libsdformat finds <include>s: model:// in the allowed folders before
// its own places (the working folder); what it cannot find, through
// `resolver`; any other file checked before it is opened (a custom model
// parser sees every include that is not .sdf or .world, resolved but not yet
// read). The first refusal is kept in `refused`.
sdf::ParserConfig confinedParser(const fs::path& sceneDir, const ResourceResolver& resolver, std::string& refused) {
    sdf::ParserConfig config;
    for (const auto& folder : resolver.folders(sceneDir)) config.AddURIPath("model://", folder.string());
    config.SetFindCallback([&resolver, &refused, sceneDir](const std::string& uri) -> std::string {
        try {
            return resolver.resolve(uri, sceneDir, ResourceResolver::Kind::Include).string();
        } catch (const SceneError& e) {
            if (refused.empty()) refused = e.what();
            return "";
        }
    });
    config.RegisterCustomModelParser([&resolver, &refused, sceneDir](const sdf::NestedInclude& include,
                                                                     sdf::Errors& errors) -> sdf::InterfaceModelPtr {
        const sdf::ElementPtr at = include.IncludeElement();
        const fs::path base = at && !at->FilePath().empty() ? fs::absolute(at->FilePath()).parent_path() : sceneDir;
        if (const auto why =
                resolver.refusal(include.ResolvedFileName(), base, "include URI '" + include.Uri() + "'")) {
            if (refused.empty()) refused = *why;
            errors.emplace_back(sdf::ErrorCode::URI_LOOKUP, *why);
        }
        return nullptr;  // allowed: libsdformat reads it as it would
    });
    return config;
}

}  // namespace

Scene loadSdfWorld(const fs::path& file, const ResourceResolver& resolver,
                   const std::vector<acoustics::Material>& materials) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) throw SceneError("scene file not found: " + file.string());
    // libsdformat cannot open relative paths.
    const fs::path absolute = fs::absolute(file).lexically_normal();
    std::string refused;  // what was refused, or not found, of an include
    const sdf::ParserConfig config = confinedParser(absolute.parent_path(), resolver, refused);
    sdf::Root root;
    sdf::Errors errors;
    try {
        errors = root.Load(absolute.string(), config);
    } catch (const std::exception& e) {
        throw SceneError(file.string() + ": invalid SDF: libsdformat threw " + e.what() +
                         " (libsdformat 12 does for an <sdf version> that is not a number, such as \"1.,9\")");
    }
    if (!errors.empty())
        throw SceneError(file.string() + ": " + (refused.empty() ? "invalid SDF:" + errorsText(errors) : refused));
    confineIncludes(root.Element(), absolute, resolver);

    WorldBuilder builder(absolute, resolver, materials);
    if (root.WorldCount() > 0) {
        const sdf::World& world = *root.WorldByIndex(0);
        for (uint64_t i = 0; i < world.ModelCount(); ++i) builder.addModel(*world.ModelByIndex(i), Pose(), "");
    } else if (root.Model()) {
        builder.addModel(*root.Model(), Pose(), "");
    } else {
        throw SceneError(file.string() + ": no <world> or <model> element");
    }
    return builder.finish();
}

}  // namespace sonarsim::scene
