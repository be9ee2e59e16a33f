// Piece files (IsoPieces.h): a binary little-endian PLY whose vertices carry their key as two
// extra uint properties and whose header records the piece in `comment isolab-piece` lines. Only
// this writer makes them, so the reader takes exactly its layout and nothing else, checks every
// count against the file's length before allocating, and names the file and the reason on any
// other input (it is fuzzed: tests/fuzz, corpus-pieces).
#include <fnmatch.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <sstream>

#include "io/FileNames.h"
#include "isolab/geom/AtomicFile.h"
#include "isolab/volume/IsoPieces.h"

namespace isolab::volume {
namespace fs = std::filesystem;

namespace {

constexpr const char* kMagic = "comment isolab-piece 1";
constexpr std::size_t kMaxHeaderBytes = 4096;
constexpr std::size_t kFaceBytes = 1 + 3 * 4;
constexpr std::size_t kChunkRecords = 1 << 16;

void putU32(unsigned char* p, uint32_t v) {
    for (int b = 0; b < 4; ++b) p[b] = static_cast<unsigned char>(v >> (8 * b));
}
uint32_t getU32(const unsigned char* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
void putF32(unsigned char* p, float f) {
    uint32_t v;
    std::memcpy(&v, &f, 4);
    putU32(p, v);
}
float getF32(const unsigned char* p) {
    const uint32_t v = getU32(p);
    float f;
    std::memcpy(&f, &v, 4);
    return f;
}

std::size_t vertexBytes(bool normals) { return (normals ? 6 : 3) * 4 + 8; }

std::string exact(double v) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    return buffer;
}

std::string headerOf(const IsoPiece& piece) {
    const PieceInfo& i = piece.info;
    char hash[20];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(i.geometryHash));
    std::ostringstream h;
    h << "ply\nformat binary_little_endian 1.0\n" << kMagic << "\n"
      << "comment isolab-piece index " << i.index << " count " << i.count << "\n"
      << "comment isolab-piece dims " << i.dims[0] << " " << i.dims[1] << " " << i.dims[2] << "\n"
      << "comment isolab-piece layers " << i.extent.firstLayer << " " << i.extent.endLayer << "\n"
      << "comment isolab-piece level " << exact(i.level) << "\n"
      << "comment isolab-piece method " << (i.method == IsoMethod::MC33 ? "mc33" : "mc") << "\n"
      << "comment isolab-piece range " << exact(i.range[0]) << " " << exact(i.range[1]) << "\n"
      << "comment isolab-piece geometry " << hash << "\n"
      << "element vertex " << piece.mesh.positions.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n";
    if (i.normals) h << "property float nx\nproperty float ny\nproperty float nz\n";
    h << "property uint key_hi\nproperty uint key_lo\n"
      << "element face " << piece.mesh.triangles.size() << "\nproperty list uchar uint vertex_indices\nend_header\n";
    return h.str();
}

/// The header's lines, read word by word in the order the writer puts them.
class HeaderReader {
public:
    explicit HeaderReader(const std::string& text) : m_lines(text) {}
    /// The next line, which must start with @p prefix; the rest in `rest`.
    bool line(const std::string& prefix, std::string& rest) {
        std::string l;
        if (!std::getline(m_lines, l) || l.compare(0, prefix.size(), prefix) != 0) return false;
        rest = l.substr(prefix.size());
        return true;
    }
    bool exactLine(const std::string& expected) {
        std::string rest;
        return line(expected, rest) && rest.empty();
    }
    /// Space-separated integers filling @p out (exactly that many, non-negative).
    template <std::size_t N>
    bool integers(const std::string& prefix, std::array<int64_t, N>& out) {
        std::string rest;
        if (!line(prefix, rest)) return false;
        const char* p = rest.data();
        const char* end = rest.data() + rest.size();
        for (std::size_t n = 0; n < N; ++n) {
            if (n > 0 && (p == end || *p++ != ' ')) return false;
            if (p == end || *p < '0' || *p > '9') return false;
            auto [next, ec] = std::from_chars(p, end, out[n]);
            if (ec != std::errc{} || next - p > 12) return false;
            p = next;
        }
        return p == end;
    }
    template <std::size_t N>
    bool reals(const std::string& prefix, std::array<double, N>& out) {
        std::string rest;
        if (!line(prefix, rest)) return false;
        std::size_t at = 0;
        for (std::size_t n = 0; n < N; ++n) {
            if (n > 0 && (at >= rest.size() || rest[at++] != ' ')) return false;
            const std::size_t stop = std::min(rest.find(' ', at), rest.size());
            const std::string word = rest.substr(at, stop - at);
            if (word.empty() || word.size() > 32) return false;
            char* endp = nullptr;
            out[n] = std::strtod(word.c_str(), &endp);
            if (endp != word.c_str() + word.size()) return false;
            at = stop;
        }
        return at == rest.size();
    }

private:
    std::istringstream m_lines;
};

/// Reads @p count records of @p bytes each, a chunk at a time, calling record(index, data) on each;
/// the first message a record returns ends the read, as does a file that ends early.
template <class Record>
std::string readRecords(std::FILE* file, uint64_t count, std::size_t bytes, const char* what, Record&& record) {
    std::vector<unsigned char> buffer;
    for (uint64_t r0 = 0; r0 < count; r0 += kChunkRecords) {
        const auto n = static_cast<std::size_t>(std::min<uint64_t>(kChunkRecords, count - r0));
        buffer.resize(n * bytes);
        if (std::fread(buffer.data(), 1, buffer.size(), file) != buffer.size()) return std::string("truncated in the ") + what;
        for (std::size_t r = 0; r < n; ++r)
            if (std::string error = record(static_cast<std::size_t>(r0) + r, buffer.data() + r * bytes); !error.empty()) return error;
    }
    return {};
}

/// Writes @p count records of @p bytes each, a chunk at a time, fill(index, data) making each.
template <class Fill>
void writeRecords(AtomicFile& file, std::size_t count, std::size_t bytes, Fill&& fill) {
    std::vector<unsigned char> buffer;
    for (std::size_t r0 = 0; r0 < count; r0 += kChunkRecords) {
        const std::size_t n = std::min(kChunkRecords, count - r0);
        buffer.assign(n * bytes, 0);
        for (std::size_t r = 0; r < n; ++r) fill(r0 + r, buffer.data() + r * bytes);
        file.write(buffer.data(), buffer.size());
    }
}

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

Status writePieceFile(const IsoPiece& piece, const fs::path& path) {
    const auto& m = piece.mesh;
    const bool normals = piece.info.normals;
    if (piece.keys.size() != m.positions.size() || (normals && m.normals.size() != m.positions.size()))
        return Status::failure("the piece has a key or a normal for some vertices only", path.string());
    AtomicFile file(path);
    if (auto ok = file.open(); !ok) return ok;
    const std::string header = headerOf(piece);
    file.write(header.data(), header.size());
    const std::size_t stride = vertexBytes(normals);
    writeRecords(file, m.positions.size(), stride, [&](std::size_t v, unsigned char* p) {
        for (int c = 0; c < 3; ++c) putF32(p + 4 * c, m.positions[v][std::size_t(c)]);
        if (normals)
            for (int c = 0; c < 3; ++c) putF32(p + 12 + 4 * c, m.normals[v][std::size_t(c)]);
        putU32(p + stride - 8, static_cast<uint32_t>(piece.keys[v] >> 32));
        putU32(p + stride - 4, static_cast<uint32_t>(piece.keys[v]));
    });
    writeRecords(file, m.triangles.size(), kFaceBytes, [&](std::size_t t, unsigned char* p) {
        p[0] = 3;
        for (int c = 0; c < 3; ++c) putU32(p + 1 + 4 * c, m.triangles[t][std::size_t(c)]);
    });
    return file.commit();
}

namespace {

/// readPieceFile, or with @p body false readPieceHeader.
Result<IsoPiece> readPiece(const fs::path& path, bool body) {
    using R = Result<IsoPiece>;
    const std::string where = path.string();
    std::error_code ec;
    if (fs::is_directory(path, ec)) return R::failure("is a folder, not a piece file", where);
    std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
    if (!file) return R::failure(std::string("cannot open: ") + std::strerror(errno), where);
    if (std::fseek(file.get(), 0, SEEK_END) != 0) return R::failure("cannot read (not a regular file?)", where);
    const long endPosition = std::ftell(file.get());
    if (endPosition < 0) return R::failure("cannot read (not a regular file?)", where);
    const auto fileSize = static_cast<uint64_t>(endPosition);
    std::rewind(file.get());

    // The header: at most kMaxHeaderBytes, up to "end_header\n".
    std::string head(static_cast<std::size_t>(std::min<uint64_t>(fileSize, kMaxHeaderBytes)), '\0');
    if (std::fread(head.data(), 1, head.size(), file.get()) != head.size()) return R::failure("cannot read the header", where);
    if (head.compare(0, 4, "ply\n") != 0) return R::failure("not a piece file (not a PLY file)", where);
    const auto endHeader = head.find("end_header\n");
    if (endHeader == std::string::npos)
        return R::failure(fileSize < kMaxHeaderBytes ? "truncated: the PLY header has no end_header" : "not a piece file (no end_header in its first 4 KiB)", where);
    const std::size_t headerBytes = endHeader + std::strlen("end_header\n");
    HeaderReader h(head.substr(0, headerBytes));

    IsoPiece piece;
    PieceInfo& info = piece.info;
    auto bad = [&](const std::string& what) { return R::failure("damaged piece header: " + what, where); };
    std::string rest;
    if (!h.exactLine("ply") || !h.exactLine("format binary_little_endian 1.0")) return R::failure("not a piece file (not binary little-endian PLY)", where);
    if (!h.exactLine(kMagic)) return R::failure("not a piece file (no 'comment isolab-piece 1' line: a mesh, not a piece of an isosurface?)", where);
    std::array<int64_t, 2> indexCount{}, layers{};
    std::array<int64_t, 3> dims{};
    if (!h.line("comment isolab-piece index ", rest)) return bad("no piece index line");
    {
        std::istringstream words(rest);
        std::string countWord;
        long long index = -1, count = -1;
        if (!(words >> index >> countWord >> count) || countWord != "count" || !words.eof()) return bad("the index line is not 'index I count N'");
        indexCount = {index, count};
    }
    if (!h.integers("comment isolab-piece dims ", dims)) return bad("no dims line");
    if (!h.integers("comment isolab-piece layers ", layers)) return bad("no layers line");
    std::array<double, 1> level{};
    std::array<double, 2> range{};
    if (!h.reals("comment isolab-piece level ", level) || !std::isfinite(level[0])) return bad("the level is not a finite number");
    if (!h.line("comment isolab-piece method ", rest) || (rest != "mc33" && rest != "mc")) return bad("the method is not mc33 or mc");
    info.method = rest == "mc33" ? IsoMethod::MC33 : IsoMethod::MarchingCubes;
    if (!h.reals("comment isolab-piece range ", range)) return bad("no range line");
    const bool allNaN = std::isnan(range[0]) && std::isnan(range[1]);
    if (!allNaN && !(std::isfinite(range[0]) && std::isfinite(range[1]) && range[0] <= range[1])) return bad("the data range is not lo <= hi");
    if (!h.line("comment isolab-piece geometry ", rest) || rest.size() != 16 ||
        std::from_chars(rest.data(), rest.data() + 16, info.geometryHash, 16).ptr != rest.data() + 16)
        return bad("the geometry fingerprint is not 16 hex digits");
    for (int a = 0; a < 3; ++a)
        if (dims[std::size_t(a)] < 2 || dims[std::size_t(a)] > (int64_t(1) << 31)) return bad("dims out of range");
    info.dims = {dims[0], dims[1], dims[2]};
    auto extent = pieceExtent(info.dims, indexCount[0], indexCount[1]);
    if (!extent) return bad(extent.errorText());
    if (extent->firstLayer != layers[0] || extent->endLayer != layers[1]) return bad("its cube layers are not those of piece I of N");
    info.index = indexCount[0];
    info.count = indexCount[1];
    info.extent = *extent;
    info.level = level[0];
    info.range = range;

    std::array<int64_t, 1> vertexCount{}, faceCount{};
    if (!h.integers("element vertex ", vertexCount)) return bad("no 'element vertex N' line");
    for (const char* name : {"x", "y", "z"})
        if (!h.exactLine(std::string("property float ") + name)) return bad("the vertex properties are not x y z [nx ny nz] key_hi key_lo");
    std::string next;
    if (!h.line("property ", next)) return bad("the vertex properties are not x y z [nx ny nz] key_hi key_lo");
    info.normals = next == "float nx";
    if (info.normals && !(h.exactLine("property float ny") && h.exactLine("property float nz") && h.line("property ", next)))
        return bad("the vertex properties are not x y z [nx ny nz] key_hi key_lo");
    if (next != "uint key_hi" || !h.exactLine("property uint key_lo")) return bad("the vertex properties are not x y z [nx ny nz] key_hi key_lo");
    if (!h.integers("element face ", faceCount)) return bad("no 'element face N' line");
    if (!h.exactLine("property list uchar uint vertex_indices") || !h.exactLine("end_header")) return bad("the face element is not a uchar/uint list");

    // Sizes against the file before allocating anything.
    const std::size_t stride = vertexBytes(info.normals);
    const uint64_t bodyBytes = fileSize - headerBytes;
    const auto vertices = static_cast<uint64_t>(vertexCount[0]), faces = static_cast<uint64_t>(faceCount[0]);
    if (vertices >= std::numeric_limits<uint32_t>::max()) return bad("more than 4 billion vertices");
    if (vertices > bodyBytes / stride || faces > bodyBytes / kFaceBytes || vertices * stride + faces * kFaceBytes > bodyBytes)
        return R::failure("truncated: the header promises " + std::to_string(vertices) + " vertices and " + std::to_string(faces) + " triangles (" +
                              std::to_string(vertices * stride + faces * kFaceBytes) + " bytes), the file holds " + std::to_string(bodyBytes) + " bytes after it",
                          where);
    if (vertices * stride + faces * kFaceBytes < bodyBytes) return R::failure("data after the last triangle (not a piece file as written?)", where);
    info.vertices = vertices;
    info.triangles = faces;
    piece.source = where;
    if (!body) return piece;

    if (std::fseek(file.get(), static_cast<long>(headerBytes), SEEK_SET) != 0) return R::failure("cannot read the vertices", where);
    auto& m = piece.mesh;
    m.positions.resize(vertices);
    if (info.normals) m.normals.resize(vertices);
    piece.keys.resize(vertices);
    const uint64_t nx = uint64_t(dims[0]), ny = uint64_t(dims[1]), sliceEdges = 3 * nx * ny;
    std::string error = readRecords(file.get(), vertices, stride, "vertices", [&](std::size_t at, const unsigned char* p) -> std::string {
        for (int c = 0; c < 3; ++c) m.positions[at][std::size_t(c)] = getF32(p + 4 * c);
        if (info.normals)
            for (int c = 0; c < 3; ++c) m.normals[at][std::size_t(c)] = getF32(p + 12 + 4 * c);
        for (int c = 0; c < 3; ++c)
            if (!std::isfinite(m.positions[at][std::size_t(c)]) || (info.normals && !std::isfinite(m.normals[at][std::size_t(c)])))
                return "vertex " + std::to_string(at) + " is not finite";
        const uint64_t key = uint64_t(getU32(p + stride - 8)) << 32 | getU32(p + stride - 4);
        piece.keys[at] = key;
        if (key == kUnsharedVertex) return {};
        // A key must be an x or y edge of a slice shared with a neighbour.
        const uint64_t axis = key % 3, cell = key / 3, i = cell % nx, j = (cell / nx) % ny;
        const auto k = static_cast<int64_t>(key / sliceEdges);
        const bool sharedSlice = (k == info.extent.firstLayer && k > 0) || (k == info.extent.endLayer && k < info.dims[2] - 1);
        if (axis == 2 || !sharedSlice || (axis == 0 && i + 1 >= nx) || (axis == 1 && j + 1 >= ny))
            return "vertex " + std::to_string(at) + " has a key that is not an edge of a slice shared with the next piece";
        return {};
    });
    if (!error.empty()) return R::failure(error, where);
    {
        std::vector<uint64_t> shared;
        for (uint64_t key : piece.keys)
            if (key != kUnsharedVertex) shared.push_back(key);
        std::sort(shared.begin(), shared.end());
        if (std::adjacent_find(shared.begin(), shared.end()) != shared.end()) return R::failure("two vertices have the same key", where);
    }
    m.triangles.resize(faces);
    error = readRecords(file.get(), faces, kFaceBytes, "triangles", [&](std::size_t at, const unsigned char* p) -> std::string {
        if (p[0] != 3) return "face " + std::to_string(at) + " is not a triangle";
        auto& tri = m.triangles[at];
        for (int c = 0; c < 3; ++c) tri[std::size_t(c)] = getU32(p + 1 + 4 * c);
        if (tri[0] >= vertices || tri[1] >= vertices || tri[2] >= vertices) return "triangle " + std::to_string(at) + " has a vertex index out of range";
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) return "triangle " + std::to_string(at) + " repeats a vertex";
        return {};
    });
    if (!error.empty()) return R::failure(error, where);
    return piece;
}

}  // namespace

Result<IsoPiece> readPieceFile(const fs::path& path) { return readPiece(path, true); }

Result<IsoPiece> readPieceHeader(const fs::path& path) { return readPiece(path, false); }

Result<std::vector<fs::path>> pieceFilesOf(const std::vector<fs::path>& paths) {
    using R = Result<std::vector<fs::path>>;
    std::vector<fs::path> files;
    for (const auto& path : paths) {
        std::error_code ec;
        const std::string name = path.filename().string();
        const bool pattern = name.find_first_of("*?[") != std::string::npos;
        if (!pattern && !fs::is_directory(path, ec)) {
            files.push_back(path);
            continue;
        }
        const fs::path folder = pattern ? (path.has_parent_path() ? path.parent_path() : fs::path(".")) : path;
        std::vector<fs::path> found;
        for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
            if (!it->is_regular_file(ec)) continue;
            const std::string entry = it->path().filename().string();
            if (pattern ? ::fnmatch(name.c_str(), entry.c_str(), FNM_PERIOD) == 0 : detail::endsWith(detail::lowerName(entry), ".ply"))
                found.push_back(it->path());
        }
        if (ec) return R::failure("cannot list the folder: " + ec.message(), folder.string());
        if (found.empty()) return R::failure(pattern ? "no file matches" : "the folder holds no .ply piece files", path.string());
        std::sort(found.begin(), found.end());
        files.insert(files.end(), found.begin(), found.end());
    }
    if (files.empty()) return R::failure("no piece files given");
    return files;
}

}  // namespace isolab::volume
