#pragma once
// The parts of the mesh readers and writers that every format shares (internal to libgeom):
// byte order, the chunked writer, tokenising, number parsing, text decoding (byte-order marks),
// and the warnings a read collects. One file per format in this folder does the rest.

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "isolab/geom/AtomicFile.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::geom::detail {

constexpr bool kLittleEndianHost = std::endian::native == std::endian::little;

template <class T>
T byteSwapped(T value) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    std::reverse(bytes, bytes + sizeof(T));
    std::memcpy(&value, bytes, sizeof(T));
    return value;
}

/// The little-endian uint32 at @p p.
inline std::uint32_t littleUint32(const char* p) {
    std::uint32_t v = 0;
    std::memcpy(&v, p, 4);
    if constexpr (!kLittleEndianHost) v = byteSwapped(v);
    return v;
}

// ---------------------------------------------------------------------------------------------
// Writing

/// Collects output in a large buffer and hands it to the AtomicFile in big chunks.
class ChunkWriter {
public:
    explicit ChunkWriter(AtomicFile& file) : m_file(file) { m_buffer.reserve(kChunk + 256); }

    void bytes(const void* data, std::size_t n) {
        const auto* p = static_cast<const char*>(data);
        m_buffer.insert(m_buffer.end(), p, p + n);
        if (m_buffer.size() >= kChunk) flush();
    }
    void text(std::string_view s) { bytes(s.data(), s.size()); }
    template <class T>
    void little(T value) {
        if constexpr (!kLittleEndianHost) value = byteSwapped(value);
        bytes(&value, sizeof(T));
    }
    /// Room for @p n more characters written directly (then advance()).
    char* reserve(std::size_t n) {
        if (m_buffer.size() + n > m_buffer.capacity()) flush();
        const std::size_t used = m_buffer.size();
        m_buffer.resize(used + n);
        return m_buffer.data() + used;
    }
    void advance(char* end) {
        m_buffer.resize(static_cast<std::size_t>(end - m_buffer.data()));
        if (m_buffer.size() >= kChunk) flush();
    }
    bool flush() {
        const bool ok = m_file.write(m_buffer.data(), m_buffer.size());
        m_buffer.clear();
        return ok;
    }

private:
    static constexpr std::size_t kChunk = std::size_t{4} << 20;
    AtomicFile& m_file;
    std::vector<char> m_buffer;
};

/// Shortest text that reads back as the same float (std::to_chars round-trip guarantee).
inline char* appendFloat(char* p, float v) { return std::to_chars(p, p + 32, v).ptr; }
inline char* appendIndex(char* p, std::uint64_t v) { return std::to_chars(p, p + 24, v).ptr; }

void writePly(const TriangleMesh& mesh, ChunkWriter& out, PlyColours colours);
void writeStl(const TriangleMesh& mesh, ChunkWriter& out);
void writeObj(const TriangleMesh& mesh, ChunkWriter& out);
void writeOff(const TriangleMesh& mesh, ChunkWriter& out);

// ---------------------------------------------------------------------------------------------
// Reading

inline std::string sizeText(std::uint64_t bytes) { return std::to_string(bytes) + " bytes"; }

/// The whole file; fails with a message naming it.
Result<std::vector<char>> readWholeFile(const std::filesystem::path& path, const std::string& where);

/// Splits text into whitespace-separated tokens, tracking lines.
class Tokens {
public:
    Tokens(const char* begin, const char* end) : m_p(begin), m_end(end) {}
    std::string_view next() {
        skipSpace();
        const char* start = m_p;
        while (m_p < m_end && !std::isspace(static_cast<unsigned char>(*m_p))) ++m_p;
        return {start, static_cast<std::size_t>(m_p - start)};
    }
    /// The rest of the current line, without surrounding white space; moves to the next line.
    std::string_view restOfLine() {
        while (m_p < m_end && *m_p != '\n' && std::isspace(static_cast<unsigned char>(*m_p))) ++m_p;
        const char* start = m_p;
        while (m_p < m_end && *m_p != '\n') ++m_p;
        const char* stop = m_p;
        while (stop > start && std::isspace(static_cast<unsigned char>(stop[-1]))) --stop;
        return {start, static_cast<std::size_t>(stop - start)};
    }
    std::size_t line() const { return m_line; }
    std::size_t remaining() const { return static_cast<std::size_t>(m_end - m_p); }

private:
    void skipSpace() {
        while (m_p < m_end && std::isspace(static_cast<unsigned char>(*m_p))) {
            if (*m_p == '\n') ++m_line;
            ++m_p;
        }
    }
    const char* m_p;
    const char* m_end;
    std::size_t m_line = 1;
};

template <class T>
bool parseNumber(std::string_view s, T& value) {
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    if (s.empty()) return false;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    return ec == std::errc() && ptr == s.data() + s.size();
}

/// @p text cut to @p max characters with "..." and non-printable bytes as '?', for messages that
/// quote a line of the file.
std::string quoteLine(std::string_view text, std::size_t max = 60);

/// The bytes of the file as UTF-8 text: a UTF-8 byte-order mark is dropped, UTF-16 (LE or BE, by
/// its byte-order mark) is decoded, with a warning. UTF-32 and malformed UTF-16 are refused.
Result<std::vector<char>> decodeText(std::vector<char> data, const std::string& where);

/// A text format must not hold NUL bytes: they mean binary data or UTF-16/32 without a
/// byte-order mark. Fails with the offset and that guess.
Status checkNoNulBytes(const std::vector<char>& data, std::string_view format, const std::string& where);

/// What one read collects: warnings about what it skipped or changed, located at the file.
class ReadNotes {
public:
    explicit ReadNotes(std::string where) : m_where(std::move(where)) {}
    const std::string& where() const { return m_where; }
    void warn(std::string message) { m_diagnostics.push_back({Severity::Warning, std::move(message), m_where}); }
    void absorb(const std::vector<Diagnostic>& diagnostics) {
        m_diagnostics.insert(m_diagnostics.end(), diagnostics.begin(), diagnostics.end());
    }
    /// A failure with @p message after the warnings so far.
    template <class T = TriangleMesh>
    Result<T> fail(std::string message) const {
        auto all = m_diagnostics;
        all.push_back({Severity::Error, std::move(message), m_where});
        return Result<T>::failure(std::move(all));
    }
    /// The mesh with the warnings; a mesh without faces is refused (a point cloud, a wire frame,
    /// text in an unexpected encoding: never an empty success).
    Result<TriangleMesh> finish(TriangleMesh mesh, std::string_view format) const;

private:
    std::string m_where;
    std::vector<Diagnostic> m_diagnostics;
};

/// Counts the faces a reader triangulated or skipped, and says so once at the end.
struct FaceTally {
    std::uint64_t polygons = 0;      ///< faces with more than three corners
    std::uint64_t fromPolygons = 0;  ///< triangles made from them
    std::uint64_t earClipped = 0;    ///< of those, non-convex faces triangulated by ear clipping
    std::uint64_t notSimple = 0;     ///< faces no ear clipping could split cleanly (fan: may overlap)
    std::uint64_t repeats = 0;       ///< faces with repeated corners removed
    std::uint64_t tooSmall = 0;      ///< faces with fewer than three distinct corners (skipped)

    void report(ReadNotes& notes) const;
};

/// Splits one face into triangles (course notes Figure 16): a triangle as it is, a convex polygon
/// as a fan from its first corner, a non-convex one by ear clipping in the plane of its Newell
/// normal (so an L-shaped or keyhole face keeps its area). Consecutive repeated corners are merged;
/// a face that visits a vertex more than twice is reduced to its distinct corners.
/// While one is alive on this thread, FaceTriangulator::split records every face it keeps (its
/// corners after merging consecutive repeats, in order): how readPolygonMesh() gets a file's
/// polygons from the same parsers that readMesh() uses.
class PolygonCapture {
public:
    PolygonCapture();
    ~PolygonCapture();
    PolygonCapture(const PolygonCapture&) = delete;
    PolygonCapture& operator=(const PolygonCapture&) = delete;
    /// The capture of this thread, or nullptr.
    static PolygonCapture* active();
    std::vector<std::uint32_t> starts{0}, vertices;

private:
    PolygonCapture* m_previous;
};

class FaceTriangulator {
public:
    /// The triangles of the face with corner vertex indices @p ids (checked < positions.size()),
    /// as triples of corner slots (0 .. ids.size() - 1); empty when the face is skipped.
    const std::vector<std::array<std::uint32_t, 3>>& split(const std::vector<std::uint32_t>& ids,
                                                          const std::vector<std::array<float, 3>>& positions, FaceTally& tally);

private:
    const std::vector<std::array<std::uint32_t, 3>>& splitFace(const std::vector<std::uint32_t>& ids,
                                                              const std::vector<std::array<float, 3>>& positions, FaceTally& tally);
    bool earClip(FaceTally& tally);
    std::vector<std::uint32_t> m_slots;  ///< the corners kept, as slots into the face
    std::vector<std::array<double, 2>> m_points;
    std::vector<std::uint32_t> m_prev, m_next;
    std::vector<std::array<std::uint32_t, 3>> m_triangles;
};

Result<TriangleMesh> readPly(const std::vector<char>& data, const std::string& where);
/// ASCII or binary STL (binary by its size first: a binary header may start with "solid").
Result<TriangleMesh> readStl(const std::vector<char>& data, const std::string& where);
Result<TriangleMesh> readBinaryStl(const std::vector<char>& data, const std::string& where);
/// Whether the file size is exactly what a binary STL's triangle count makes.
bool hasBinaryStlSize(const std::vector<char>& data);
Result<TriangleMesh> readObj(const std::vector<char>& data, const std::string& where);
Result<TriangleMesh> readOff(const std::vector<char>& data, const std::string& where);

}  // namespace isolab::geom::detail
