// STL: binary written (facet normals from the geometry); binary and ASCII read, vertices welded by
// exact position. An ASCII file may hold several `solid ... endsolid` blocks: all are read.
#include "io/MeshIOCommon.h"
#include "isolab/geom/Math.h"

namespace isolab::geom::detail {

void writeStl(const TriangleMesh& mesh, ChunkWriter& out) {
    char header[80] = {};
    const char title[] = "binary STL written by Isolab (LPS mm)";
    std::memcpy(header, title, sizeof(title) - 1);
    out.bytes(header, sizeof(header));
    out.little(static_cast<std::uint32_t>(mesh.triangles.size()));
    for (const auto& t : mesh.triangles) {
        const auto& p0 = mesh.positions[t[0]];
        const auto& p1 = mesh.positions[t[1]];
        const auto& p2 = mesh.positions[t[2]];
        const Vec3d a{p0[0], p0[1], p0[2]};
        const Vec3d n = normalized(cross(Vec3d{p1[0], p1[1], p1[2]} - a, Vec3d{p2[0], p2[1], p2[2]} - a));
        out.little(static_cast<float>(n.x));
        out.little(static_cast<float>(n.y));
        out.little(static_cast<float>(n.z));
        for (const auto* p : {&p0, &p1, &p2})
            for (float v : *p) out.little(v);
        out.little(std::uint16_t{0});
    }
}

namespace {

/// Welds vertices of equal position (bitwise, with -0 taken as +0) in first-seen order, with an
/// open-addressing hash table sized once for the worst case.
class PositionWelder {
public:
    explicit PositionWelder(std::size_t maxVertices, TriangleMesh& mesh) : m_mesh(mesh) {
        std::size_t size = 16;
        while (size < 2 * maxVertices) size *= 2;
        m_slots.assign(size, kEmpty);
        m_mesh.positions.reserve(maxVertices);
    }
    std::uint32_t index(std::array<float, 3> p) {
        for (float& v : p) v += 0.0f;  // -0 + 0 = +0
        const std::size_t mask = m_slots.size() - 1;
        for (std::size_t slot = hash(p) & mask;; slot = (slot + 1) & mask) {
            std::uint32_t& entry = m_slots[slot];
            if (entry == kEmpty) {
                entry = static_cast<std::uint32_t>(m_mesh.positions.size());
                m_mesh.positions.push_back(p);
                return entry;
            }
            if (std::memcmp(m_mesh.positions[entry].data(), p.data(), sizeof(p)) == 0) return entry;
        }
    }

private:
    static constexpr std::uint32_t kEmpty = UINT32_MAX;
    static std::size_t hash(const std::array<float, 3>& p) {
        std::uint64_t h = 0x9E3779B97F4A7C15ull;
        for (float v : p) {
            h ^= std::bit_cast<std::uint32_t>(v);
            h *= 0xFF51AFD7ED558CCDull;
            h ^= h >> 32;
        }
        return static_cast<std::size_t>(h);
    }
    TriangleMesh& m_mesh;
    std::vector<std::uint32_t> m_slots;
};

Result<TriangleMesh> readAsciiStl(const std::vector<char>& data, const std::string& where) {
    ReadNotes notes(where);
    Tokens tokens(data.data(), data.data() + data.size());
    TriangleMesh mesh;
    // Welding needs a bound up front: a vertex line has at least 13 characters ("vertex 0 0 0\n").
    PositionWelder welder(data.size() / 13 + 1, mesh);
    const auto fail = [&](const std::string& what) { return notes.fail("ASCII STL line " + std::to_string(tokens.line()) + ": " + what); };
    std::vector<std::string> solids;  // their names, quoted
    std::size_t unknownWords = 0;
    std::string firstUnknown;
    std::string_view token = tokens.next();
    if (token != "solid") return fail("expected 'solid'");
    while (token == "solid") {
        solids.push_back(quoteLine(tokens.restOfLine(), 40));
        std::array<std::uint32_t, 3> t{};
        int corner = 0;
        bool ended = false;
        for (token = tokens.next(); !token.empty(); token = tokens.next()) {
            if (token == "vertex") {
                std::array<float, 3> v{};
                for (float& c : v)
                    if (!parseNumber(tokens.next(), c)) return fail("bad vertex coordinate");
                if (corner == 3) return fail("facet with more than three vertices");
                t[static_cast<std::size_t>(corner++)] = welder.index(v);
            } else if (token == "endfacet") {
                if (corner != 3) return fail("facet without three vertices");
                mesh.triangles.push_back(t);
                corner = 0;
            } else if (token == "endsolid") {
                tokens.restOfLine();  // the solid's name
                ended = true;
                break;
            } else if (token == "solid") {
                return fail("'solid' inside a solid (missing endsolid)");
            } else if (token != "facet" && token != "normal" && token != "outer" && token != "loop" && token != "endloop") {
                double number = 0;
                if (!parseNumber(token, number) && unknownWords++ == 0)
                    firstUnknown = quoteLine(token, 30) + " at line " + std::to_string(tokens.line());
            }
        }
        if (!ended) return fail("file is truncated (no endsolid)");
        token = tokens.next();
    }
    if (!token.empty())
        notes.warn("ignored what follows the last endsolid (line " + std::to_string(tokens.line()) + ": " + quoteLine(token, 30) + ")");
    if (unknownWords > 0) notes.warn("skipped " + std::to_string(unknownWords) + " unknown words (first " + firstUnknown + ")");
    if (solids.size() > 1) {
        std::string names;
        for (std::size_t i = 0; i < solids.size() && i < 8; ++i) names += (i ? ", " : "") + solids[i];
        if (solids.size() > 8) names += ", ...";
        notes.warn("ASCII STL holds " + std::to_string(solids.size()) + " solids (" + names +
                   "): all are read into one mesh, vertices welded by position");
    }
    mesh.positions.shrink_to_fit();
    return notes.finish(std::move(mesh), "STL");
}

}  // namespace

bool hasBinaryStlSize(const std::vector<char>& data) {
    return data.size() >= 84 && 84 + 50 * std::uint64_t{littleUint32(data.data() + 80)} == data.size();
}

Result<TriangleMesh> readBinaryStl(const std::vector<char>& data, const std::string& where) {
    ReadNotes notes(where);
    if (data.size() < 84) return notes.fail("binary STL is truncated (" + sizeText(data.size()) + ", header needs 84)");
    std::uint64_t count = littleUint32(data.data() + 80);
    const std::uint64_t needed = 84 + 50 * count;
    if (needed > data.size())
        return notes.fail("binary STL is truncated: " + std::to_string(count) + " triangles need " + sizeText(needed) +
                          ", the file has " + sizeText(data.size()));
    const std::uint64_t held = (data.size() - 84) / 50;
    if (count == 0 && held > 0 && (data.size() - 84) % 50 == 0) {
        // Some exporters leave the count at 0; the size says how many triangles follow.
        notes.warn("binary STL header says 0 triangles but the file holds " + std::to_string(held) + ": read them all");
        count = held;
    } else if (needed < data.size()) {
        notes.warn("ignored " + sizeText(data.size() - needed) + " after the " + std::to_string(count) +
                   " triangles the binary STL header announces");
    }
    TriangleMesh mesh;
    mesh.triangles.reserve(count);
    PositionWelder welder(std::size_t{3} * count, mesh);
    const char* p = data.data() + 84;
    for (std::uint64_t i = 0; i < count; ++i, p += 50) {
        std::array<std::uint32_t, 3> t{};
        for (std::size_t k = 0; k < 3; ++k) {
            std::array<float, 3> v;
            std::memcpy(v.data(), p + 12 + 12 * k, 12);
            if constexpr (!kLittleEndianHost)
                for (float& c : v) c = byteSwapped(c);
            t[k] = welder.index(v);
        }
        mesh.triangles.push_back(t);
    }
    mesh.positions.shrink_to_fit();
    return notes.finish(std::move(mesh), "STL");
}

Result<TriangleMesh> readStl(const std::vector<char>& data, const std::string& where) {
    // Binary files may also start with "solid": trust the size first.
    if (hasBinaryStlSize(data)) return readBinaryStl(data, where);
    const std::string_view head(data.data(), std::min<std::size_t>(data.size(), 5));
    if (head == "solid") {
        auto ascii = readAsciiStl(data, where);
        if (ascii || data.size() < 84) return ascii;
        auto binary = readBinaryStl(data, where);
        return binary ? binary : ascii;
    }
    return readBinaryStl(data, where);
}

}  // namespace isolab::geom::detail
