// Mesh sidecar files of scene format versions 2 and 3 (the rules: SceneFile.h): content-addressed
// binary PLY files in "<scene file name>.payload" beside the scene file, written before the scene
// file and pruned after it, read back with every reference and size checked before anything is
// allocated.
#include "SceneFilePayload.h"

#include <cstring>
#include <string_view>

#include <nlohmann/json.hpp>

#include "isolab/geom/MeshIO.h"

namespace isolab::plugin::detail {

namespace fs = std::filesystem;
using nlohmann::json;
using MeshPtr = std::shared_ptr<const geom::TriangleMesh>;

namespace {

constexpr std::string_view kPayloadSuffix = ".payload";
constexpr std::string_view kSidecarPrefix = "mesh-";
constexpr std::string_view kSidecarExtension = ".ply";
/// The largest mesh file read (or written: a larger mesh stays inline).
constexpr std::uint64_t kMaxSidecarBytes = std::uint64_t{4} << 30;
/// The most a PLY header may take (geom::readMesh reads headers up to 1 MiB).
constexpr std::uint64_t kMaxPlyHeaderBytes = std::uint64_t{1} << 20;
/// Bytes per vertex (float32 x y z, and nx ny nz, and red green blue) and per triangle (uchar 3,
/// int32 a b c).
constexpr std::uint64_t kPositionBytes = 12, kNormalBytes = 12, kColourBytes = 12, kTriangleBytes = 13;

/// FNV-1a, 64 bits (Fowler, Noll, Vo), fed little-endian words.
class Fnv1a64 {
public:
    void byte(std::uint8_t b) {
        m_hash ^= b;
        m_hash *= 0x100000001b3ull;
    }
    void word(std::uint64_t value, int bytes) {
        for (int i = 0; i < bytes; ++i) byte(static_cast<std::uint8_t>(value >> (8 * i)));
    }
    void real(float value) {
        std::uint32_t bits;
        std::memcpy(&bits, &value, sizeof bits);
        word(bits, 4);
    }
    std::uint64_t value() const { return m_hash; }

private:
    std::uint64_t m_hash = 0xcbf29ce484222325ull;
};

std::string hex16(std::uint64_t value) {
    static constexpr char kDigits[] = "0123456789abcdef";
    std::string s(16, '0');
    for (int i = 15; i >= 0; --i, value >>= 4) s[static_cast<std::size_t>(i)] = kDigits[value & 0xf];
    return s;
}

bool endsWith(std::string_view s, std::string_view suffix) {
    return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

bool isSidecarName(std::string_view name) {
    return name.size() > kSidecarPrefix.size() + kSidecarExtension.size() && name.substr(0, kSidecarPrefix.size()) == kSidecarPrefix &&
           endsWith(name, kSidecarExtension);
}

/// A file or folder name a reference may use: not empty, not "." or "..", no '/' or control
/// characters (NUL included: the name must reach the file system whole).
bool isPlainName(std::string_view name) {
    if (name.empty() || name == "." || name == "..") return false;
    for (char c : name)
        if (c == '/' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return false;
    return true;
}

/// The reference as it may appear in a message: control characters as '?'.
std::string printable(std::string_view text) {
    std::string out(text.substr(0, 200));
    for (char& c : out)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    return text.size() > 200 ? out + "..." : out;
}

/// What is wrong with a reference's path (empty: nothing): the rule of SceneFile.h.
std::string referenceProblem(const std::string& file) {
    if (file.empty()) return "is empty";
    if (file.front() == '/') return "is an absolute path: a scene names its mesh files relative to itself, in a .payload folder beside it";
    std::vector<std::string_view> parts;
    for (std::size_t begin = 0;;) {
        const std::size_t slash = file.find('/', begin);
        parts.push_back(std::string_view(file).substr(begin, slash == std::string::npos ? std::string::npos : slash - begin));
        if (slash == std::string::npos) break;
        begin = slash + 1;
    }
    for (std::string_view part : parts)
        if (part == "..") return "leaves the scene's folder ('..'): a scene's mesh files lie in a .payload folder beside it";
    const bool plain = parts.size() == 2 && isPlainName(parts[0]) && isPlainName(parts[1]);
    if (!plain || parts[0].size() <= kPayloadSuffix.size() || !endsWith(parts[0], kPayloadSuffix) || !isSidecarName(parts[1]))
        return "is not a file 'mesh-*.ply' in a .payload folder beside the scene (as 'scene.json.payload/mesh-<hash>.ply')";
    return {};
}

bool sameContent(const geom::TriangleMesh& a, const geom::TriangleMesh& b) {
    return a.positions == b.positions && a.normals == b.normals && a.colours == b.colours && a.triangles == b.triangles;
}

/// The size geom::writeMesh gives a mesh as PLY: libgeom's header (PlyIO.cpp, writePly) and the
/// data. Should that writer change, existing files are only written once more.
std::uint64_t plySize(const geom::TriangleMesh& mesh) {
    constexpr std::string_view kHeaderText =
        "ply\nformat binary_little_endian 1.0\ncomment Isolab: LPS mm\nelement vertex \nproperty float x\nproperty float y\n"
        "property float z\nelement face \nproperty list uchar int vertex_indices\nend_header\n";
    constexpr std::string_view kNormalsText = "property float nx\nproperty float ny\nproperty float nz\n";
    constexpr std::string_view kColoursText =
        "comment Isolab: vertex colours linear RGB\nproperty float red\nproperty float green\nproperty float blue\n";
    const bool normals = mesh.hasNormals(), colours = mesh.hasColours();
    const std::uint64_t v = mesh.vertexCount(), t = mesh.triangleCount();
    const std::uint64_t header = kHeaderText.size() + (normals ? kNormalsText.size() : 0) + (colours ? kColoursText.size() : 0) +
                                 std::to_string(v).size() + std::to_string(t).size();
    return header + v * (kPositionBytes + (normals ? kNormalBytes : 0) + (colours ? kColourBytes : 0)) + t * kTriangleBytes;
}

/// Whether geom::readMesh gives the mesh back exactly from its PLY file.
bool fitsSidecar(const geom::TriangleMesh& mesh) {
    const std::size_t v = mesh.vertexCount();
    if (mesh.triangles.empty() || (!mesh.normals.empty() && mesh.normals.size() != v)) return false;
    // Colours go as float32 (PlyColours::LinearFloat); the reader clamps to [0, 1], so others stay inline.
    if (!mesh.colours.empty() && mesh.colours.size() != v) return false;
    for (const auto& c : mesh.colours)
        for (float x : c)
            if (!(x >= 0 && x <= 1)) return false;
    if (v > kMaxSidecarBytes / kPositionBytes || mesh.triangleCount() > kMaxSidecarBytes / kTriangleBytes) return false;
    if (plySize(mesh) > kMaxSidecarBytes) return false;
    for (const auto& t : mesh.triangles)
        if (t[0] >= v || t[1] >= v || t[2] >= v || t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) return false;
    return true;
}

std::string firstErrorMessage(const std::vector<Diagnostic>& diagnostics) {
    for (const auto& d : diagnostics)
        if (d.severity == Severity::Error) return d.message;
    return "unknown error";
}

}  // namespace

std::uint64_t meshHash(const geom::TriangleMesh& mesh) {
    Fnv1a64 h;
    h.word(mesh.vertexCount(), 8);
    h.word(mesh.triangleCount(), 8);
    for (const auto& p : mesh.positions)
        for (float c : p) h.real(c);
    if (mesh.hasNormals())
        for (const auto& n : mesh.normals)
            for (float c : n) h.real(c);
    if (mesh.hasColours())
        for (const auto& rgb : mesh.colours)
            for (float c : rgb) h.real(c);
    for (const auto& t : mesh.triangles)
        for (std::uint32_t i : t) h.word(i, 4);
    return h.value();
}

// ---- writing ----

SidecarPlan::SidecarPlan(const fs::path& sceneFile)
    : m_sceneFile(sceneFile), m_folderName(sceneFile.filename().string() + std::string(kPayloadSuffix)) {
    m_folder = sceneFile.parent_path() / m_folderName;
}

std::string SidecarPlan::add(const MeshPtr& mesh) {
    if (!mesh || !isPlainName(m_folderName) || !fitsSidecar(*mesh)) return {};
    const std::string name = std::string(kSidecarPrefix) + hex16(meshHash(*mesh)) + std::string(kSidecarExtension);
    const auto [it, added] = m_meshes.emplace(name, mesh);
    if (!added && it->second != mesh && !sameContent(*it->second, *mesh)) return {};  // a hash collision: this one stays inline
    return m_folderName + "/" + name;
}

Status SidecarPlan::write() {
    if (m_meshes.empty()) return Ok{};
    const std::string where = m_sceneFile.string();
    std::error_code ec;
    if (!fs::is_directory(m_folder, ec)) {
        m_createdFolder = fs::create_directory(m_folder, ec);
        if (ec) return Status::failure("cannot create the folder '" + m_folderName + "' for its mesh files: " + ec.message(), where);
    }
    for (const auto& [name, mesh] : m_meshes) {
        const fs::path file = m_folder / name;
        const auto status = fs::symlink_status(file, ec);
        if (fs::is_regular_file(status) && fs::file_size(file, ec) == plySize(*mesh) && !ec) continue;  // content-addressed: already there
        const bool existed = fs::exists(status);
        if (auto written = geom::writeMesh(*mesh, file, geom::MeshFormat::Ply, {.plyColours = geom::PlyColours::LinearFloat}); !written) {
            rollBack();
            return Status::failure("cannot write the mesh file '" + m_folderName + "/" + name + "': " + firstErrorMessage(written.diagnostics()),
                                   where);
        }
        if (!existed) m_created.push_back(file);
    }
    return Ok{};
}

void SidecarPlan::rollBack() {
    std::error_code ec;
    for (const auto& file : m_created) fs::remove(file, ec);
    m_created.clear();
    if (m_createdFolder) fs::remove(m_folder, ec);  // only when empty
    m_createdFolder = false;
}

std::vector<Diagnostic> SidecarPlan::removeStale() const {
    std::vector<Diagnostic> warnings;
    std::error_code ec;
    if (!fs::is_directory(fs::symlink_status(m_folder, ec))) return warnings;  // none, or a link: not ours to prune
    std::vector<fs::path> stale;
    for (fs::directory_iterator it(m_folder, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (isSidecarName(name) && !m_meshes.count(name) && fs::is_regular_file(it->symlink_status(ec))) stale.push_back(it->path());
    }
    for (const auto& file : stale)
        if (!fs::remove(file, ec) && ec)
            warnings.push_back({Severity::Warning,
                                "could not delete the old mesh file '" + m_folderName + "/" + file.filename().string() + "': " + ec.message(),
                                m_sceneFile.string()});
    if (m_meshes.empty()) fs::remove(m_folder, ec);  // only when empty
    return warnings;
}

// ---- reading ----

Result<MeshPtr> SidecarReader::read(const json& ref, const std::string& location, const std::string& pointer, std::vector<Diagnostic>& warnings) {
    using R = Result<MeshPtr>;
    const std::string at = location + ": " + pointer + "/file";
    const auto fileIt = ref.find("file");
    if (fileIt == ref.end() || !fileIt->is_string()) return R::failure("needs the mesh file's path (text)", at);
    const std::string file = fileIt->get<std::string>();
    const std::string named = "the mesh file '" + printable(file) + "'";
    std::uint64_t counts[2] = {0, 0};
    const char* const keys[2] = {"vertices", "triangles"};
    for (int i = 0; i < 2; ++i) {
        const auto it = ref.find(keys[i]);
        if (it == ref.end() || !it->is_number_unsigned())
            return R::failure(named + " needs its number of " + keys[i] + " ('" + keys[i] + "', a whole number)",
                              location + ": " + pointer + "/" + keys[i]);
        counts[i] = it->get<std::uint64_t>();
    }
    const std::uint64_t vertices = counts[0], triangles = counts[1];
    if (const std::string problem = referenceProblem(file); !problem.empty()) return R::failure(named + " " + problem, at);
    if (m_baseDir.empty())
        return R::failure(named + " cannot be read: this scene text has no folder to read mesh files from (load the scene file instead)", at);
    const auto checkCounts = [&](const geom::TriangleMesh& mesh) -> std::string {
        if (mesh.vertexCount() != vertices)
            return named + " has " + std::to_string(mesh.vertexCount()) + " vertices, the scene says " + std::to_string(vertices);
        if (mesh.triangleCount() != triangles)
            return named + " has " + std::to_string(mesh.triangleCount()) + " triangles, the scene says " + std::to_string(triangles);
        return {};
    };
    if (const auto done = m_read.find(file); done != m_read.end()) {
        if (const std::string problem = checkCounts(*done->second); !problem.empty()) return R::failure(problem, at);
        return done->second;
    }

    // Sizes first, so a reference or a file that does not fit its counts allocates nothing.
    const std::string counted = std::to_string(vertices) + " vertices and " + std::to_string(triangles) + " triangles";
    if (vertices > kMaxSidecarBytes / kPositionBytes || triangles > kMaxSidecarBytes / kTriangleBytes ||
        vertices * kPositionBytes + triangles * kTriangleBytes > kMaxSidecarBytes)
        return R::failure(named + " would hold " + counted + ", more than the 4 GiB a mesh file may hold", at);
    const fs::path path = m_baseDir / file;
    std::error_code ec;
    const auto status = fs::symlink_status(path, ec);
    if (!fs::exists(status)) return R::failure(named + " is missing", at);
    if (!fs::is_regular_file(status)) return R::failure(named + " is not a regular file", at);
    const std::uint64_t size = fs::file_size(path, ec);
    if (ec) return R::failure(named + " cannot be read: " + ec.message(), at);
    const std::uint64_t least = vertices * kPositionBytes + triangles * kTriangleBytes;
    const std::uint64_t most = vertices * (kPositionBytes + kNormalBytes + kColourBytes) + triangles * kTriangleBytes + kMaxPlyHeaderBytes;
    if (size > kMaxSidecarBytes) return R::failure(named + " is " + std::to_string(size) + " bytes, more than the 4 GiB a mesh file may hold", at);
    if (size < least) return R::failure(named + " is " + std::to_string(size) + " bytes, too small for " + counted + " (truncated?)", at);
    if (size > most) return R::failure(named + " is " + std::to_string(size) + " bytes, more than " + counted + " take", at);

    auto mesh = geom::readMesh(path);
    if (!mesh) return R::failure(named + " cannot be read: " + firstErrorMessage(mesh.diagnostics()), at);
    if (const std::string problem = checkCounts(*mesh); !problem.empty()) return R::failure(problem, at);
    for (const auto& d : mesh.diagnostics()) warnings.push_back({Severity::Warning, named + ": " + d.message, at});
    auto shared = std::make_shared<const geom::TriangleMesh>(std::move(*mesh));
    m_read.emplace(file, shared);
    return MeshPtr(std::move(shared));
}

}  // namespace isolab::plugin::detail
