// OFF (Geomview's Object File Format), ASCII: written with triangles; read with the header
// variants [ST][C][N][4][n]OFF, polygons triangulated (FaceTriangulator). Vertex normals (NOFF) are kept; colours
// and texture coordinates are skipped with a warning. Binary OFF is refused.
#include <cmath>

#include "io/MeshIOCommon.h"

namespace isolab::geom::detail {

void writeOff(const TriangleMesh& mesh, ChunkWriter& out) {
    // ASCII OFF (Geomview): header, counts "V F E", positions, faces "3 a b c" (0-based).
    out.text("OFF\n# written by Isolab (LPS mm)\n");
    out.text(std::to_string(mesh.positions.size()) + " " + std::to_string(mesh.triangles.size()) + " 0\n");
    for (const auto& v : mesh.positions) {
        char* p = out.reserve(128);
        for (int k = 0; k < 3; ++k) {
            if (k) *p++ = ' ';
            p = appendFloat(p, v[static_cast<std::size_t>(k)]);
        }
        *p++ = '\n';
        out.advance(p);
    }
    for (const auto& t : mesh.triangles) {
        char* p = out.reserve(96);
        *p++ = '3';
        for (std::uint32_t v : t) {
            *p++ = ' ';
            p = appendIndex(p, v);
        }
        *p++ = '\n';
        out.advance(p);
    }
}

namespace {

/// The header keyword's prefixes (Geomview OFF(5)): what each vertex line holds besides x y z.
struct OffVariant {
    bool texCoords = false;  ///< ST: s t after the normal and colour
    bool colours = false;    ///< C: a colour after the normal
    bool normals = false;    ///< N: nx ny nz after the position
    bool homogeneous = false;  ///< 4: x y z w
    bool dimension = false;  ///< n: the dimension follows the keyword
};

/// Parses "[ST][C][N][4][n]OFF"; false when @p word is not such a keyword.
bool parseKeyword(std::string_view word, OffVariant& v) {
    const auto take = [&word](std::string_view prefix) {
        if (word.substr(0, prefix.size()) != prefix) return false;
        word.remove_prefix(prefix.size());
        return true;
    };
    v.texCoords = take("ST");
    v.colours = take("C");
    v.normals = take("N");
    v.homogeneous = take("4");
    v.dimension = take("n");
    return word == "OFF";
}

}  // namespace

Result<TriangleMesh> readOff(const std::vector<char>& data, const std::string& where) {
    ReadNotes notes(where);
    const char* p = data.data();
    const char* end = p + data.size();
    std::size_t lineNumber = 0;
    // The next non-empty, non-comment line's tokens.
    const auto nextLine = [&](Tokens& out) {
        while (p < end) {
            const char* lineEnd = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
            if (!lineEnd) lineEnd = end;
            ++lineNumber;
            const char* hash = static_cast<const char*>(std::memchr(p, '#', static_cast<std::size_t>(lineEnd - p)));
            out = Tokens(p, hash ? hash : lineEnd);
            p = lineEnd == end ? end : lineEnd + 1;
            Tokens probe = out;
            if (!probe.next().empty()) return true;
        }
        return false;
    };
    const auto fail = [&](const std::string& what) { return notes.fail("OFF line " + std::to_string(lineNumber) + ": " + what); };
    Tokens tokens(p, p);
    if (!nextLine(tokens)) return notes.fail("empty OFF file");
    OffVariant variant;
    std::string_view countToken = tokens.next();
    std::uint64_t number = 0;
    if (parseKeyword(countToken, variant)) {
        countToken = tokens.next();  // counts may follow on the same line
        if (countToken == "BINARY") return fail("binary OFF is not supported (save it as ASCII OFF)");
    } else if (!parseNumber(countToken, number)) {  // the keyword is optional: a file may start with the counts
        return fail("not an OFF file (expected the keyword OFF, got " + quoteLine(countToken, 30) + ")");
    }
    if (auto text = checkNoNulBytes(data, "OFF", where); !text) return Result<TriangleMesh>::failureFrom(text);
    const auto nextToken = [&](std::string_view& token) {
        token = tokens.next();
        if (token.empty() && nextLine(tokens)) token = tokens.next();
        return !token.empty();
    };
    if (countToken.empty() && !nextToken(countToken)) return fail("missing vertex and face counts");
    std::size_t coordinates = variant.homogeneous ? 4 : 3;
    if (variant.dimension) {
        std::uint64_t dimension = 0;
        if (!parseNumber(countToken, dimension) || dimension + (variant.homogeneous ? 1 : 0) != coordinates)
            return fail("nOFF with dimension " + std::string(countToken) + ": only 3D meshes are read");
        if (!nextToken(countToken)) return fail("missing vertex and face counts");
    }
    std::uint64_t vertexCount = 0, faceCount = 0;
    std::string_view faceToken;
    if (!parseNumber(countToken, vertexCount) || !nextToken(faceToken) || !parseNumber(faceToken, faceCount))
        return fail("bad vertex or face count");
    // Each vertex and face needs at least a few bytes: reject counts the file cannot hold.
    if (vertexCount > data.size() / 2 || faceCount > data.size() / 2 || vertexCount > 0xffffffffull)
        return fail("counts " + std::to_string(vertexCount) + " vertices, " + std::to_string(faceCount) + " faces exceed the file size");

    TriangleMesh mesh;
    mesh.positions.resize(vertexCount);
    if (variant.normals) mesh.normals.resize(vertexCount);
    bool homogeneousDivided = false;
    for (std::uint64_t i = 0; i < vertexCount; ++i) {
        if (!nextLine(tokens)) return fail("file ends before vertex " + std::to_string(i));
        double c[4] = {0, 0, 0, 1};
        for (std::size_t k = 0; k < coordinates; ++k)
            if (!parseNumber(tokens.next(), c[k]) || !std::isfinite(c[k])) return fail("bad coordinate");
        if (variant.homogeneous && c[3] != 1) {
            if (c[3] == 0) return fail("vertex at infinity (w = 0)");
            homogeneousDivided = true;
        }
        mesh.positions[i] = {static_cast<float>(c[0] / c[3]), static_cast<float>(c[1] / c[3]), static_cast<float>(c[2] / c[3])};
        if (variant.normals)
            for (float& n : mesh.normals[i])
                if (!parseNumber(tokens.next(), n) || !std::isfinite(n)) return fail("bad normal (NOFF)");
    }
    if (homogeneousDivided) notes.warn("4OFF homogeneous coordinates divided by w");
    if (variant.colours) notes.warn("vertex colours not kept (COFF)");
    if (variant.texCoords) notes.warn("texture coordinates not kept (STOFF)");

    FaceTally tally;
    FaceTriangulator triangulator;
    std::uint64_t faceColours = 0;
    std::vector<std::uint32_t> polygon;
    for (std::uint64_t f = 0; f < faceCount; ++f) {
        if (!nextLine(tokens)) return fail("file ends before face " + std::to_string(f));
        std::uint64_t n = 0;
        if (!parseNumber(tokens.next(), n)) return fail("bad polygon size");
        polygon.clear();
        for (std::uint64_t k = 0; k < n; ++k) {
            std::uint64_t index = 0;
            const std::string_view token = tokens.next();
            if (token.empty()) return fail("face " + std::to_string(f) + " has fewer than the " + std::to_string(n) + " indices it announces");
            if (!parseNumber(token, index)) return fail("bad vertex index");
            if (index >= vertexCount) return fail("vertex index " + std::to_string(index) + " out of range");
            polygon.push_back(static_cast<std::uint32_t>(index));
        }
        if (!tokens.next().empty()) ++faceColours;  // "n i0 ... colour"
        for (const auto& t : triangulator.split(polygon, mesh.positions, tally))
            mesh.triangles.push_back({polygon[t[0]], polygon[t[1]], polygon[t[2]]});
    }
    if (faceColours) notes.warn("face colours not kept (" + std::to_string(faceColours) + " faces)");
    tally.report(notes);
    if (nextLine(tokens)) notes.warn("ignored what follows the last face (line " + std::to_string(lineNumber) + ")");
    return notes.finish(std::move(mesh), "OFF");
}

}  // namespace isolab::geom::detail
