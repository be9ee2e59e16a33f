// Wavefront OBJ: positions, normals (per vertex, or per corner at creases) and faces written;
// polygonal faces read and triangulated (FaceTriangulator). What a triangle mesh cannot hold (points, lines,
// free-form curves and surfaces, texture coordinates, materials, vertex colours) is skipped with
// a warning that counts it.
#include <cmath>
#include <limits>
#include <map>

#include "io/MeshIOCommon.h"

namespace isolab::geom::detail {

void writeObj(const TriangleMesh& mesh, ChunkWriter& out) {
    const bool normals = mesh.hasNormals();
    out.text("# OBJ written by Isolab (LPS mm)\n");
    const auto line = [&out](const char* tag, const std::array<float, 3>& v) {
        char* p = out.reserve(128);
        for (const char* c = tag; *c; ++c) *p++ = *c;
        for (int k = 0; k < 3; ++k) {
            *p++ = ' ';
            p = appendFloat(p, v[static_cast<std::size_t>(k)]);
        }
        *p++ = '\n';
        out.advance(p);
    };
    for (const auto& v : mesh.positions) line("v", v);
    if (normals)
        for (const auto& n : mesh.normals) line("vn", n);
    // Corner normals that differ from their vertex's (creases) follow as extra vn lines.
    const bool corners = normals && mesh.hasCornerNormals();
    std::uint64_t extra = mesh.normals.size();
    std::vector<std::array<std::uint64_t, 3>> cornerIndex;
    if (corners) {
        cornerIndex.resize(mesh.triangles.size());
        std::map<std::array<float, 3>, std::uint64_t> written;  // each distinct extra normal once
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
            for (std::size_t c = 0; c < 3; ++c) {
                const auto& n = mesh.cornerNormals[t][c];
                const std::uint32_t v = mesh.triangles[t][c];
                if (n == mesh.normals[v]) {
                    cornerIndex[t][c] = std::uint64_t{v} + 1;
                    continue;
                }
                const auto [it, added] = written.try_emplace(n, extra + 1);
                if (added) {
                    line("vn", n);
                    ++extra;
                }
                cornerIndex[t][c] = it->second;
            }
    }
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        char* p = out.reserve(128);
        *p++ = 'f';
        for (std::size_t c = 0; c < 3; ++c) {
            const std::uint32_t v = mesh.triangles[t][c];
            *p++ = ' ';
            p = appendIndex(p, std::uint64_t{v} + 1);
            if (normals) {
                *p++ = '/';
                *p++ = '/';
                p = appendIndex(p, corners ? cornerIndex[t][c] : std::uint64_t{v} + 1);
            }
        }
        *p++ = '\n';
        out.advance(p);
    }
}

namespace {

bool isOneOf(std::string_view word, std::initializer_list<std::string_view> list) {
    return std::find(list.begin(), list.end(), word) != list.end();
}

/// Statements that only group or display the geometry: nothing of the surface is lost.
bool isGroupingStatement(std::string_view k) {
    return isOneOf(k, {"o", "g", "s", "mg", "lod", "bevel", "c_interp", "d_interp", "shadow_obj", "trace_obj", "ctech", "stech"});
}
/// Free-form geometry (OBJ spec, "Free-form curve/surface attributes" and "body statements").
bool isFreeFormStatement(std::string_view k) {
    return isOneOf(k, {"vp", "cstype", "deg", "bmat", "step", "curv", "curv2", "surf", "parm", "trim", "hole", "scrv", "sp", "end", "con"});
}

/// Counts of one kind of skipped statement, with the first line it was on.
struct Skipped {
    std::uint64_t count = 0;
    std::size_t firstLine = 0;
    std::string firstWord;
    void add(std::size_t line, std::string_view word) {
        if (count++ == 0) {
            firstLine = line;
            firstWord = std::string(word);
        }
    }
};

/// The parts of the file a triangle mesh cannot hold, said once each at the end.
struct ObjSkips {
    Skipped points, lines, freeForm, unknown, colours;
    std::uint64_t texCoords = 0, materials = 0;

    void report(ReadNotes& notes) const {
        const auto at = [](const Skipped& s) { return " (first at line " + std::to_string(s.firstLine) + ")"; };
        if (points.count) notes.warn("skipped " + std::to_string(points.count) + " point statements (p)" + at(points));
        if (lines.count) notes.warn("skipped " + std::to_string(lines.count) + " line statements (l)" + at(lines));
        if (freeForm.count)
            notes.warn("skipped " + std::to_string(freeForm.count) + " free-form curve/surface statements (" + freeForm.firstWord +
                       ", ...)" + at(freeForm) + ": only polygonal faces are read");
        if (unknown.count)
            notes.warn("skipped " + std::to_string(unknown.count) + " unknown statements (first " + quoteLine(unknown.firstWord, 30) +
                       " at line " + std::to_string(unknown.firstLine) + ")");
        if (colours.count) notes.warn("vertex colours not kept (" + std::to_string(colours.count) + " vertices)");
        if (texCoords) notes.warn("texture coordinates not kept (" + std::to_string(texCoords) + " vt)");
        if (materials) notes.warn("materials not kept (" + std::to_string(materials) + " mtllib/usemtl/usemap/maplib statements)");
    }
};

/// The file's logical lines: a backslash at the end of a line continues it on the next (OBJ spec).
class LogicalLines {
public:
    LogicalLines(const char* begin, const char* end) : m_p(begin), m_end(end) {}
    /// The next line (without its newline); false at the end. lineNumber() is its first line's.
    bool next(std::string_view& line) {
        if (m_p >= m_end) return false;
        m_first = ++m_line;
        std::string_view part = take();
        if (!continues(part)) {
            line = part;
            return true;
        }
        m_joined.clear();
        while (continues(part) && m_p < m_end) {
            m_joined.append(part.data(), part.size());
            m_joined.back() = ' ';
            ++m_line;
            part = take();
        }
        m_joined.append(part.data(), part.size());
        line = m_joined;
        return true;
    }
    std::size_t lineNumber() const { return m_first; }

private:
    std::string_view take() {
        const char* lineEnd = static_cast<const char*>(std::memchr(m_p, '\n', static_cast<std::size_t>(m_end - m_p)));
        if (!lineEnd) lineEnd = m_end;
        std::string_view s(m_p, static_cast<std::size_t>(lineEnd - m_p));
        m_p = lineEnd == m_end ? m_end : lineEnd + 1;
        while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
        return s;
    }
    static bool continues(std::string_view s) { return !s.empty() && s.back() == '\\'; }
    const char* m_p;
    const char* m_end;
    std::size_t m_line = 0, m_first = 0;
    std::string m_joined;
};

}  // namespace

Result<TriangleMesh> readObj(const std::vector<char>& data, const std::string& where) {
    ReadNotes notes(where);
    if (auto text = checkNoNulBytes(data, "OBJ", where); !text) return Result<TriangleMesh>::failureFrom(text);
    TriangleMesh mesh;
    std::vector<std::array<float, 3>> normalList;
    std::size_t texCoordCount = 0;
    struct Corner {
        std::int64_t v, vt, vn;
    };
    // Faces are kept as corners until the end: positive indices may refer to vertices defined later.
    std::vector<Corner> faceCorners;
    struct Face {
        std::size_t first, count, line;
    };
    std::vector<Face> faces;
    FaceTally tally;
    ObjSkips skips;

    LogicalLines lines(data.data(), data.data() + data.size());
    std::string_view text;
    // Positive indices may refer forward; they are checked once everything is read. Negative ones
    // are relative to the elements defined so far.
    const auto resolve = [](std::int64_t index, std::size_t countSoFar) -> std::int64_t {
        if (index > 0) return index - 1;
        if (index < 0) return static_cast<std::int64_t>(countSoFar) + index;
        return -1;
    };
    while (lines.next(text)) {
        const std::size_t lineNumber = lines.lineNumber();
        Tokens tokens(text.data(), text.data() + text.size());
        const std::string_view keyword = tokens.next();
        const auto fail = [&](const std::string& what) { return notes.fail("OBJ line " + std::to_string(lineNumber) + ": " + what); };
        if (keyword.empty() || keyword.front() == '#') continue;
        if (keyword == "v" || keyword == "vn") {
            std::array<float, 3> v{};
            for (float& c : v)
                if (const std::string_view t = tokens.next(); !parseNumber(t, c))
                    return fail(t.empty() ? "missing coordinate" : "bad coordinate " + quoteLine(t, 30));
            (keyword == "v" ? mesh.positions : normalList).push_back(v);
            if (keyword == "v") {
                std::size_t extra = 0;
                for (std::string_view t = tokens.next(); !t.empty() && t.front() != '#'; t = tokens.next()) ++extra;
                if (extra >= 3) skips.colours.add(lineNumber, keyword);  // "v x y z r g b [a]"; one extra is w
            }
        } else if (keyword == "vt") {
            ++texCoordCount;
            ++skips.texCoords;
        } else if (keyword == "f" || keyword == "fo") {
            const std::size_t first = faceCorners.size();
            for (std::string_view token = tokens.next(); !token.empty() && token.front() != '#'; token = tokens.next()) {
                Corner c{-1, -1, -1};
                std::int64_t* fields[3] = {&c.v, &c.vt, &c.vn};
                const std::size_t counts[3] = {mesh.positions.size(), texCoordCount, normalList.size()};
                std::size_t field = 0;
                while (true) {
                    const std::size_t slash = token.find('/');
                    const std::string_view part = token.substr(0, slash);
                    if (!part.empty()) {
                        std::int64_t index = 0;
                        if (!parseNumber(part, index) || index == 0) return fail("bad index '" + std::string(part) + "'");
                        *fields[field] = resolve(index, counts[field]);
                        if (*fields[field] < 0) return fail("index " + std::string(part) + " out of range");
                    } else if (field == 0) {
                        return fail("face corner without a vertex index");
                    }
                    if (slash == std::string_view::npos) break;
                    token.remove_prefix(slash + 1);
                    if (++field == 3) return fail("face corner with more than three indices");
                }
                faceCorners.push_back(c);
            }
            faces.push_back({first, faceCorners.size() - first, lineNumber});
        } else if (keyword == "p") {
            skips.points.add(lineNumber, keyword);
        } else if (keyword == "l") {
            skips.lines.add(lineNumber, keyword);
        } else if (isFreeFormStatement(keyword)) {
            skips.freeForm.add(lineNumber, keyword);
        } else if (isOneOf(keyword, {"mtllib", "usemtl", "usemap", "maplib"})) {
            ++skips.materials;
        } else if (!isGroupingStatement(keyword) && !isOneOf(keyword, {"call", "csh"})) {
            skips.unknown.add(lineNumber, keyword);
        }
    }

    const std::size_t vertexCount = mesh.positions.size();
    for (const Face& face : faces)
        for (std::size_t k = face.first; k < face.first + face.count; ++k) {
            const auto at = "OBJ line " + std::to_string(face.line) + ": ";
            if (faceCorners[k].v >= static_cast<std::int64_t>(vertexCount))
                return notes.fail(at + "vertex index " + std::to_string(faceCorners[k].v + 1) + " out of range (" +
                                  std::to_string(vertexCount) + " vertices)");
            if (faceCorners[k].vn >= static_cast<std::int64_t>(normalList.size()))
                return notes.fail(at + "normal index " + std::to_string(faceCorners[k].vn + 1) + " out of range (" +
                                  std::to_string(normalList.size()) + " normals)");
        }
    if (vertexCount > std::numeric_limits<std::uint32_t>::max()) return notes.fail("too many vertices");
    // Per triangle corner: the normal index (or -1).
    std::vector<std::int64_t> cornerNormals;
    bool allCornersHaveNormals = true;
    FaceTriangulator triangulator;
    std::vector<std::uint32_t> ids;
    for (const Face& face : faces) {
        ids.clear();
        for (std::size_t k = face.first; k < face.first + face.count; ++k) ids.push_back(static_cast<std::uint32_t>(faceCorners[k].v));
        for (const auto& t : triangulator.split(ids, mesh.positions, tally)) {
            mesh.triangles.push_back({ids[t[0]], ids[t[1]], ids[t[2]]});
            for (std::uint32_t slot : t) {
                const std::int64_t n = faceCorners[face.first + slot].vn;
                cornerNormals.push_back(n);
                if (n < 0) allCornersHaveNormals = false;
            }
        }
    }
    skips.report(notes);
    tally.report(notes);

    // Per-vertex normals only when every corner names one and each vertex always gets the same.
    if (!normalList.empty() && !mesh.triangles.empty() && allCornersHaveNormals) {
        bool identity = normalList.size() == vertexCount;
        for (std::size_t c = 0; c < cornerNormals.size() && identity; ++c)
            identity = cornerNormals[c] == mesh.triangles[c / 3][c % 3];
        if (identity) {
            mesh.normals = std::move(normalList);
        } else {
            std::vector<std::int64_t> normalOf(vertexCount, -1);
            bool consistent = true;
            for (std::size_t c = 0; c < cornerNormals.size() && consistent; ++c) {
                std::int64_t& n = normalOf[mesh.triangles[c / 3][c % 3]];
                if (n < 0) n = cornerNormals[c];
                consistent = n == cornerNormals[c];
            }
            if (consistent) {
                mesh.normals.assign(vertexCount, {0, 0, 0});
                for (std::size_t v = 0; v < vertexCount; ++v)
                    if (normalOf[v] >= 0) mesh.normals[v] = normalList[static_cast<std::size_t>(normalOf[v])];
            } else {
                // Creases: the corners keep their own normals; a vertex gets the normalised sum
                // of its distinct corner normals (as libgeom's primitives do).
                mesh.cornerNormals.resize(mesh.triangles.size());
                std::vector<std::array<double, 3>> sum(vertexCount, {0, 0, 0});
                std::vector<std::vector<std::array<float, 3>>> seen(vertexCount);
                for (std::size_t c = 0; c < cornerNormals.size(); ++c) {
                    const auto& n = normalList[static_cast<std::size_t>(cornerNormals[c])];
                    mesh.cornerNormals[c / 3][c % 3] = n;
                    const std::uint32_t v = mesh.triangles[c / 3][c % 3];
                    auto& list = seen[v];
                    if (std::find(list.begin(), list.end(), n) != list.end()) continue;
                    list.push_back(n);
                    for (std::size_t k = 0; k < 3; ++k) sum[v][k] += n[k];
                }
                mesh.normals.assign(vertexCount, {0, 0, 0});
                for (std::size_t v = 0; v < vertexCount; ++v) {
                    const double len = std::sqrt(sum[v][0] * sum[v][0] + sum[v][1] * sum[v][1] + sum[v][2] * sum[v][2]);
                    if (len > 0)
                        mesh.normals[v] = {static_cast<float>(sum[v][0] / len), static_cast<float>(sum[v][1] / len),
                                           static_cast<float>(sum[v][2] / len)};
                }
            }
        }
    }
    return notes.finish(std::move(mesh), "OBJ");
}

}  // namespace isolab::geom::detail
