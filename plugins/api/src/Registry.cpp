// The registry: all-or-nothing commits of what each plugin registers, lookups by id, verb and
// extension.
#include "isolab/plugin/Registry.h"

#include <algorithm>
#include <cctype>
#include <set>

#include "isolab/geom/MeshIO.h"

namespace isolab::plugin {

namespace {

bool validId(const std::string& id) {
    if (id.empty() || !std::islower(static_cast<unsigned char>(id[0]))) return false;
    return std::all_of(id.begin(), id.end(), [](char c) {
        return std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '-' ||
               c == '_' || c == '.';
    });
}

bool validExtension(const std::string& e) {
    return e.size() > 1 && e[0] == '.' &&
           std::none_of(e.begin(), e.end(), [](char c) { return std::isupper(static_cast<unsigned char>(c)) || c == '/'; });
}

template <class T>
const T* firstMatching(const std::vector<T>& list, const std::filesystem::path& path) {
    for (const auto& item : list)
        if (matchesExtension(path, item.extensions)) return &item;
    return nullptr;
}

}  // namespace

void Registry::reserveVerbs(const std::vector<std::string>& verbs) {
    m_reservedVerbs.insert(m_reservedVerbs.end(), verbs.begin(), verbs.end());
}

Status Registry::add(Registrar&& r) {
    std::vector<Diagnostic> problems;
    const std::string& plugin = r.m_plugin;
    auto problem = [&](const std::string& message) { problems.push_back({Severity::Error, message, "plugin '" + plugin + "'"}); };
    std::set<std::string> ids;  // ids new in this registration
    auto claimId = [&](const std::string& kind, const std::string& id) {
        if (!validId(id)) problem(kind + " id '" + id + "' is invalid (lower case letters, digits, '.', '-', '_')");
        else if (const std::string owner = ownerOf(kind, id); !owner.empty())
            problem(kind + " id '" + id + "' is already registered by '" + owner + "'");
        else if (!ids.insert(kind + ":" + id).second) problem(kind + " id '" + id + "' is registered twice");
    };
    std::set<std::string> verbs;
    for (const auto& a : r.m_algorithms) {
        if (!a) {
            problem("a null algorithm");
            continue;
        }
        const AlgorithmInfo info = a->info();
        claimId("algorithm", info.id);
        const auto parameters = a->parameters();
        if (auto ok = checkParameterTable(parameters, info.id); !ok)
            problems.insert(problems.end(), ok.diagnostics().begin(), ok.diagnostics().end());
        if (!validId(info.verb) || info.verb.find('.') != std::string::npos) problem("algorithm '" + info.id + "' needs a CLI verb (lower case, no dots)");
        else if (std::find(m_reservedVerbs.begin(), m_reservedVerbs.end(), info.verb) != m_reservedVerbs.end())
            problem("algorithm '" + info.id + "': verb '" + info.verb + "' is a built-in isolab-cli verb");
        else if (const Algorithm* other = algorithmForVerb(info.verb))
            problem("algorithm '" + info.id + "': verb '" + info.verb + "' is taken by '" + other->info().id + "'");
        else if (!verbs.insert(info.verb).second) problem("verb '" + info.verb + "' is used twice");
        for (const auto& p : info.positionals) {
            const ParameterSpec* spec = findParameter(parameters, p);
            if (!spec) problem("algorithm '" + info.id + "': positional '" + p + "' is not a parameter");
            else if (spec->type == ParameterType::Bool) problem("algorithm '" + info.id + "': positional '" + p + "' cannot be a bool");
        }
    }
    for (const auto& t : r.m_nodeTypes) {
        claimId("node type", t.type);
        if (auto ok = checkParameterTable(allProperties(t), "node type '" + t.type + "'"); !ok)
            problems.insert(problems.end(), ok.diagnostics().begin(), ok.diagnostics().end());
    }
    auto checkIo = [&](const std::string& kind, const std::string& id, const std::vector<std::string>& extensions, bool hasFunction) {
        claimId(kind, id);
        if (extensions.empty()) problem(kind + " '" + id + "' lists no extensions");
        for (const auto& e : extensions)
            if (!validExtension(e)) problem(kind + " '" + id + "': extension '" + e + "' must be lower case and start with '.'");
        if (!hasFunction) problem(kind + " '" + id + "' has no function");
    };
    for (const auto& i : r.m_meshImporters) checkIo("mesh importer", i.id, i.extensions, static_cast<bool>(i.read));
    for (const auto& e : r.m_meshExporters) checkIo("mesh exporter", e.id, e.extensions, static_cast<bool>(e.write));
    for (const auto& i : r.m_sceneImporters) checkIo("scene importer", i.id, i.extensions, static_cast<bool>(i.read));
    for (const auto& e : r.m_sceneExporters) checkIo("scene exporter", e.id, e.extensions, static_cast<bool>(e.write));
    for (const auto& v : r.m_videoExporters) checkIo("video exporter", v.id, v.extensions, static_cast<bool>(v.open));
    for (const auto& s : r.m_sceneRenderers) {
        claimId("scene renderer", s.id);
        if (!s.render) problem("scene renderer '" + s.id + "' has no function");
    }
    if (!problems.empty()) return Status::failure(std::move(problems));

    for (auto& a : r.m_algorithms) {
        m_owners.push_back({"algorithm", a->info().id, plugin});
        m_algorithms.push_back(std::move(a));
    }
    for (auto& t : r.m_nodeTypes) {
        m_owners.push_back({"node type", t.type, plugin});
        ISOLAB_CHECK(m_nodeTypes.add(std::move(t)).ok());
    }
    const auto adopt = [&](const char* kind, auto& from, auto& to) {
        for (auto& item : from) {
            m_owners.push_back({kind, item.id, plugin});
            to.push_back(std::move(item));
        }
    };
    adopt("mesh importer", r.m_meshImporters, m_meshImporters);
    adopt("mesh exporter", r.m_meshExporters, m_meshExporters);
    adopt("scene importer", r.m_sceneImporters, m_sceneImporters);
    adopt("scene exporter", r.m_sceneExporters, m_sceneExporters);
    adopt("scene renderer", r.m_sceneRenderers, m_sceneRenderers);
    adopt("video exporter", r.m_videoExporters, m_videoExporters);
    return Ok{};
}

const Algorithm* Registry::algorithm(const std::string& id) const {
    for (const auto& a : m_algorithms)
        if (a->info().id == id) return a.get();
    return nullptr;
}

const Algorithm* Registry::algorithmForVerb(const std::string& verb) const {
    for (const auto& a : m_algorithms)
        if (a->info().verb == verb) return a.get();
    return nullptr;
}

std::vector<const Algorithm*> Registry::algorithms() const {
    std::vector<const Algorithm*> out;
    for (const auto& a : m_algorithms) out.push_back(a.get());
    return out;
}

std::string Registry::ownerOf(const std::string& id) const {
    for (const auto& o : m_owners)
        if (o.id == id) return o.plugin;
    return {};
}

std::string Registry::ownerOf(const std::string& kind, const std::string& id) const {
    for (const auto& o : m_owners)
        if (o.kind == kind && o.id == id) return o.plugin;
    return {};
}

Contribution Registry::contributionOf(const std::string& plugin) const {
    Contribution c;
    auto mine = [&](const char* kind, const std::string& id) { return ownerOf(kind, id) == plugin; };
    for (const auto& a : m_algorithms)
        if (const auto info = a->info(); mine("algorithm", info.id)) {
            c.algorithms.push_back(info.id);
            c.verbs.push_back(info.verb);
        }
    for (const auto& name : m_nodeTypes.names())
        if (mine("node type", name)) c.nodeTypes.push_back(name);
    for (const auto& i : m_meshImporters)
        if (mine("mesh importer", i.id)) c.importers.push_back(i.id);
    for (const auto& i : m_sceneImporters)
        if (mine("scene importer", i.id)) c.importers.push_back(i.id);
    for (const auto& e : m_meshExporters)
        if (mine("mesh exporter", e.id)) c.exporters.push_back(e.id);
    for (const auto& e : m_sceneExporters)
        if (mine("scene exporter", e.id)) c.exporters.push_back(e.id);
    for (const auto& s : m_sceneRenderers)
        if (mine("scene renderer", s.id)) c.renderers.push_back(s.id);
    for (const auto& v : m_videoExporters)
        if (mine("video exporter", v.id)) c.videoExporters.push_back(v.id);
    return c;
}

const MeshImporter* Registry::meshImporterFor(const std::filesystem::path& path) const { return firstMatching(m_meshImporters, path); }
const MeshExporter* Registry::meshExporterFor(const std::filesystem::path& path) const { return firstMatching(m_meshExporters, path); }
const SceneImporter* Registry::sceneImporterFor(const std::filesystem::path& path) const { return firstMatching(m_sceneImporters, path); }
const SceneExporter* Registry::sceneExporterFor(const std::filesystem::path& path) const { return firstMatching(m_sceneExporters, path); }
const VideoExporter* Registry::videoExporterFor(const std::filesystem::path& path) const { return firstMatching(m_videoExporters, path); }

const SceneRenderer* Registry::sceneRenderer(const std::string& id) const {
    for (const auto& s : m_sceneRenderers)
        if (s.id == id) return &s;
    return nullptr;
}

Result<geom::TriangleMesh> Registry::readMesh(const std::filesystem::path& path, Context& context) const {
    const MeshImporter* importer = meshImporterFor(path);
    if (!importer) return Result<geom::TriangleMesh>::failure("no mesh importer for this file type", path.string());
    auto mesh = importer->read(path, context);
    // What the reader skipped or changed goes with the run's report (the CLI prints it, the GUI shows it).
    if (mesh)
        for (const auto& d : mesh.diagnostics())
            if (d.severity == Severity::Warning) context.warn(d.message, d.location);
    return mesh;
}

Status Registry::writeMesh(const geom::TriangleMesh& mesh, const std::filesystem::path& path, Context& context) const {
    const MeshExporter* exporter = meshExporterFor(path);
    if (!exporter) return Status::failure("no mesh exporter for this file type", path.string());
    return exporter->write(mesh, path, context);
}

void Registry::clear() {
    m_algorithms.clear();
    m_nodeTypes = NodeTypes();
    m_meshImporters.clear();
    m_meshExporters.clear();
    m_sceneImporters.clear();
    m_sceneExporters.clear();
    m_sceneRenderers.clear();
    m_videoExporters.clear();
    m_owners.clear();
}

void registerCore(Registrar& registrar) {
    for (auto& type : coreNodeTypes()) registrar.addNodeType(std::move(type));
    const struct {
        const char* id;
        const char* label;
        const char* extension;
        geom::MeshFormat format;
    } formats[] = {{"core.ply", "PLY (binary)", ".ply", geom::MeshFormat::Ply},
                   {"core.stl", "STL (binary)", ".stl", geom::MeshFormat::Stl},
                   {"core.obj", "Wavefront OBJ", ".obj", geom::MeshFormat::Obj},
                   {"core.off", "OFF (ASCII)", ".off", geom::MeshFormat::Off}};
    for (const auto& f : formats) {
        registrar.addMeshImporter({f.id, f.label, {f.extension}, [](const std::filesystem::path& path, Context&) {
                                       return geom::readMesh(path);
                                   }});
        const geom::MeshFormat format = f.format;
        registrar.addMeshExporter({f.id, f.label, {f.extension},
                                   [format](const geom::TriangleMesh& mesh, const std::filesystem::path& path, Context&) {
                                       return geom::writeMesh(mesh, path, format);
                                   }});
    }
}

}  // namespace isolab::plugin
