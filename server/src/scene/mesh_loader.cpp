#include "scene/mesh_loader.hpp"

#include <algorithm>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include <osg/Geometry>
#include <osg/NodeVisitor>
#include <osgDB/Callbacks>
#include <osgDB/FileNameUtils>
#include <osgDB/ReadFile>
#include <osgDB/Registry>
#include <osgUtil/SmoothingVisitor>

#include "scene/mesh_tiling.hpp"
#include "scene/scene_error.hpp"

namespace sonarsim::scene {

namespace {

// Cos(incidence) comes from per-vertex normals. Anything else goes through
// GL's "current normal", which can be stale (see shapes.cpp): an overall
// normal is copied to every vertex, and a geometry with no usable normals
// gets creased ones, facet normals across edges sharper than 30°.
class NormalFixer : public osg::NodeVisitor {
public:
    NormalFixer() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
    void apply(osg::Geometry& g) override {
        const unsigned vertices = g.getVertexArray() ? g.getVertexArray()->getNumElements() : 0;
        const auto* n = dynamic_cast<const osg::Vec3Array*>(g.getNormalArray());
        if (n && n->getBinding() == osg::Array::BIND_PER_VERTEX && n->size() == vertices) return;
        if (n && n->getBinding() == osg::Array::BIND_OVERALL && !n->empty()) {
            osg::ref_ptr<osg::Vec3Array> perVertex = new osg::Vec3Array(osg::Array::BIND_PER_VERTEX, vertices);
            std::fill(perVertex->begin(), perVertex->end(), n->front());
            g.setNormalArray(perVertex);
            return;
        }
        osgUtil::SmoothingVisitor::smooth(g, osg::PI / 6);
    }
};

void ensureNormals(osg::Node& node) {
    NormalFixer fixer;
    node.accept(fixer);
}

// osgDB plugins find what a file refers to through findDataFile, and read it
// through a ReadFileCallback (the Options', else the Registry's), both of
// which this takes. A refusal is noted, and the file reported as absent: an
// exception thrown through a plugin could leave osgDB's state half-changed.
// Nodes that load later (a PagedLOD, on a pager's thread) keep the Options,
// so this owns its guard and locks what it notes.
class ConfinedFiles : public osgDB::FindFileCallback, public osgDB::ReadFileCallback {
public:
    explicit ConfinedFiles(FileGuard mayRead) : mayRead_(std::move(mayRead)) {}

    std::optional<std::string> firstRefusal() const {
        const std::lock_guard<std::mutex> lock(mutex_);
        return refusals_.empty() ? std::nullopt : std::optional<std::string>(refusals_.front());
    }

    // The file comes back with its symlinks resolved: what is opened is what was checked.
    std::string findDataFile(const std::string& name, const osgDB::Options* options,
                             osgDB::CaseSensitivity sensitivity) override {
        const std::string found = osgDB::Registry::instance()->findDataFileImplementation(name, options, sensitivity);
        if (found.empty()) return found;
        if (const auto why = mayRead_(found, name)) {
            refuse(*why);
            return "";
        }
        std::error_code ec;
        const std::filesystem::path real = std::filesystem::weakly_canonical(found, ec);
        return ec ? found : real.string();
    }

    // A server address (the curl plugin) is never looked up as a file.
    using Result = osgDB::ReaderWriter::ReadResult;
    Result readNode(const std::string& f, const osgDB::Options* o) override {
        return local(f) ? osgDB::ReadFileCallback::readNode(f, o) : Result::FILE_NOT_FOUND;
    }
    Result readImage(const std::string& f, const osgDB::Options* o) override {
        return local(f) ? osgDB::ReadFileCallback::readImage(f, o) : Result::FILE_NOT_FOUND;
    }
    Result readObject(const std::string& f, const osgDB::Options* o) override {
        return local(f) ? osgDB::ReadFileCallback::readObject(f, o) : Result::FILE_NOT_FOUND;
    }
    Result readHeightField(const std::string& f, const osgDB::Options* o) override {
        return local(f) ? osgDB::ReadFileCallback::readHeightField(f, o) : Result::FILE_NOT_FOUND;
    }
    Result readShader(const std::string& f, const osgDB::Options* o) override {
        return local(f) ? osgDB::ReadFileCallback::readShader(f, o) : Result::FILE_NOT_FOUND;
    }
    Result readScript(const std::string& f, const osgDB::Options* o) override {
        return local(f) ? osgDB::ReadFileCallback::readScript(f, o) : Result::FILE_NOT_FOUND;
    }
    Result openArchive(const std::string& f, osgDB::ReaderWriter::ArchiveStatus s, unsigned int hint,
                       const osgDB::Options* o) override {
        return local(f) ? osgDB::ReadFileCallback::openArchive(f, s, hint, o) : Result::FILE_NOT_FOUND;
    }

private:
    bool local(const std::string& name) {
        if (!osgDB::containsServerAddress(name)) return true;
        refuse("'" + name + "' is a remote URL; a scene reads local files only");
        return false;
    }
    void refuse(std::string why) {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (refusals_.size() < 16) refusals_.push_back(std::move(why));  // only the first is reported
    }

    FileGuard mayRead_;
    mutable std::mutex mutex_;
    std::vector<std::string> refusals_;
};

// A plugin that reads without passing its Options on reaches the Registry's
// callbacks: `confined` stands there while a mesh loads (scenes load on one thread).
class RegistryConfined {
public:
    explicit RegistryConfined(ConfinedFiles* confined)
        : registry_(*osgDB::Registry::instance()),
          find_(registry_.getFindFileCallback()),
          read_(registry_.getReadFileCallback()) {
        registry_.setFindFileCallback(confined);
        registry_.setReadFileCallback(confined);
    }
    ~RegistryConfined() {
        registry_.setFindFileCallback(find_.get());
        registry_.setReadFileCallback(read_.get());
    }
    RegistryConfined(const RegistryConfined&) = delete;
    RegistryConfined& operator=(const RegistryConfined&) = delete;

private:
    osgDB::Registry& registry_;
    osg::ref_ptr<osgDB::FindFileCallback> find_;
    osg::ref_ptr<osgDB::ReadFileCallback> read_;
};

}  // namespace

osg::ref_ptr<osg::Node> loadMesh(const std::filesystem::path& file, FileGuard mayRead) {
    osg::ref_ptr<osgDB::Options> options = new osgDB::Options;
    osg::ref_ptr<ConfinedFiles> confined = new ConfinedFiles(std::move(mayRead));
    options->setFindFileCallback(confined.get());
    options->setReadFileCallback(confined.get());
    // noRotation: SDF meshes are z-up already; the obj plugin would otherwise
    // turn y-up into z-up. generateFacetNormals: an OBJ without normals gets
    // facet normals, not normals smoothed across a box's corners.
    // noTriStripPolygons: the plugin would otherwise reorder the triangles for
    // a GPU vertex cache, in time quadratic in their number (minutes for 500k).
    options->setOptionString("noRotation generateFacetNormals noTriStripPolygons");
    osg::ref_ptr<osg::Node> node;
    {
        const RegistryConfined whileLoading(confined.get());
        node = osgDB::readRefNodeFile(file.string(), options.get());
    }
    if (const auto why = confined->firstRefusal()) throw SceneError("mesh '" + file.string() + "': " + *why);
    if (!node)
        throw SceneError("mesh '" + file.string() + "' could not be read by osgDB (unsupported or corrupt file)");
    ensureNormals(*node);
    tileLargeGeometries(*node);
    return node;
}

}  // namespace sonarsim::scene
