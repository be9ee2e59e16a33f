#include "isolab/geom/MeshIO.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "isolab/geom/AtomicFile.h"
#include "isolab/geom/Math.h"

namespace isolab::geom {

namespace {

constexpr bool kLittleEndianHost = std::endian::native == std::endian::little;

template <class T>
T byteSwapped(T value) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    std::reverse(bytes, bytes + sizeof(T));
    std::memcpy(&value, bytes, sizeof(T));
    return value;
}

std::string lowerExtension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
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
        m_used = m_buffer.size();
        m_buffer.resize(m_used + n);
        return m_buffer.data() + m_used;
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
    std::size_t m_used = 0;
};

Status checkWritable(const TriangleMesh& mesh, const std::string& where) {
    const std::size_t n = mesh.positions.size();
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
        const auto& t = mesh.triangles[i];
        if (t[0] >= n || t[1] >= n || t[2] >= n)
            return Status::failure("triangle " + std::to_string(i) + " has a vertex index out of range (" +
                                       std::to_string(n) + " vertices)",
                                   where);
    }
    return Ok{};
}

void writePly(const TriangleMesh& mesh, ChunkWriter& out) {
    const bool normals = mesh.hasNormals();
    std::string header = "ply\nformat binary_little_endian 1.0\ncomment Isolab: LPS mm\n";
    header += "element vertex " + std::to_string(mesh.positions.size()) + "\n";
    header += "property float x\nproperty float y\nproperty float z\n";
    if (normals) header += "property float nx\nproperty float ny\nproperty float nz\n";
    header += "element face " + std::to_string(mesh.triangles.size()) + "\n";
    header += "property list uchar int vertex_indices\nend_header\n";
    out.text(header);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        for (float v : mesh.positions[i]) out.little(v);
        if (normals)
            for (float v : mesh.normals[i]) out.little(v);
    }
    for (const auto& t : mesh.triangles) {
        out.little(std::uint8_t{3});
        for (std::uint32_t v : t) out.little(static_cast<std::int32_t>(v));
    }
}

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

/// Shortest text that reads back as the same float (std::to_chars round-trip guarantee).
char* appendFloat(char* p, float v) {
    return std::to_chars(p, p + 32, v).ptr;
}
char* appendIndex(char* p, std::uint64_t v) { return std::to_chars(p, p + 24, v).ptr; }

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

// ---------------------------------------------------------------------------------------------
// Reading

std::string sizeText(std::uint64_t bytes) { return std::to_string(bytes) + " bytes"; }

Result<std::vector<char>> readWholeFile(const std::filesystem::path& path, const std::string& where) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
        return Result<std::vector<char>>::failure("not a regular file", where);
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return Result<std::vector<char>>::failure(std::string("cannot open: ") + std::strerror(errno), where);
    std::vector<char> data;
    char chunk[1 << 16];
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec) data.reserve(static_cast<std::size_t>(size));
    std::size_t n;
    while ((n = std::fread(chunk, 1, sizeof(chunk), f)) > 0) data.insert(data.end(), chunk, chunk + n);
    const bool failed = std::ferror(f) != 0;
    const int error = errno;
    std::fclose(f);
    if (failed) return Result<std::vector<char>>::failure(std::string("read error: ") + std::strerror(error), where);
    return data;
}

/// Splits text into whitespace-separated tokens, tracking lines (for ASCII PLY and STL).
class Tokens {
public:
    Tokens(const char* begin, const char* end) : m_p(begin), m_end(end) {}
    std::string_view next() {
        while (m_p < m_end && std::isspace(static_cast<unsigned char>(*m_p))) {
            if (*m_p == '\n') ++m_line;
            ++m_p;
        }
        const char* start = m_p;
        while (m_p < m_end && !std::isspace(static_cast<unsigned char>(*m_p))) ++m_p;
        return {start, static_cast<std::size_t>(m_p - start)};
    }
    std::size_t line() const { return m_line; }
    std::size_t remaining() const { return static_cast<std::size_t>(m_end - m_p); }

private:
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

// --- PLY ---

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<PlyType> plyTypeFromName(std::string_view name) {
    if (name == "char" || name == "int8") return PlyType::Int8;
    if (name == "uchar" || name == "uint8") return PlyType::UInt8;
    if (name == "short" || name == "int16") return PlyType::Int16;
    if (name == "ushort" || name == "uint16") return PlyType::UInt16;
    if (name == "int" || name == "int32") return PlyType::Int32;
    if (name == "uint" || name == "uint32") return PlyType::UInt32;
    if (name == "float" || name == "float32") return PlyType::Float32;
    if (name == "double" || name == "float64") return PlyType::Float64;
    return std::nullopt;
}

std::size_t plyTypeSize(PlyType t) {
    switch (t) {
        case PlyType::Int8: case PlyType::UInt8: return 1;
        case PlyType::Int16: case PlyType::UInt16: return 2;
        case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
        case PlyType::Float64: return 8;
    }
    return 0;
}

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::Float32;  ///< value type (item type for lists)
    bool list = false;
    PlyType countType = PlyType::UInt8;
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;
};

enum class PlyEncoding { Ascii, BinaryLittle, BinaryBig };

/// Reads binary PLY values with bounds checks.
class BinarySource {
public:
    BinarySource(const char* begin, const char* end, bool bigEndian) : m_p(begin), m_end(end), m_big(bigEndian) {}
    bool read(PlyType type, double& value) {
        const std::size_t n = plyTypeSize(type);
        if (static_cast<std::size_t>(m_end - m_p) < n) return false;
        switch (type) {
            case PlyType::Int8: value = get<std::int8_t>(); break;
            case PlyType::UInt8: value = get<std::uint8_t>(); break;
            case PlyType::Int16: value = get<std::int16_t>(); break;
            case PlyType::UInt16: value = get<std::uint16_t>(); break;
            case PlyType::Int32: value = get<std::int32_t>(); break;
            case PlyType::UInt32: value = get<std::uint32_t>(); break;
            case PlyType::Float32: value = get<float>(); break;
            case PlyType::Float64: value = get<double>(); break;
        }
        return true;
    }
    std::size_t remaining() const { return static_cast<std::size_t>(m_end - m_p); }

private:
    template <class T>
    T get() {
        T v;
        std::memcpy(&v, m_p, sizeof(T));
        m_p += sizeof(T);
        if (m_big == kLittleEndianHost) v = byteSwapped(v);
        return v;
    }
    const char* m_p;
    const char* m_end;
    bool m_big;
};

class AsciiSource {
public:
    AsciiSource(const char* begin, const char* end) : m_tokens(begin, end) {}
    bool read(PlyType, double& value) { return parseNumber(m_tokens.next(), value); }
    std::size_t remaining() const { return m_tokens.remaining(); }

private:
    Tokens m_tokens;
};

struct PlyHeader {
    PlyEncoding encoding = PlyEncoding::BinaryLittle;
    std::vector<PlyElement> elements;
    std::size_t dataOffset = 0;
};

Result<PlyHeader> parsePlyHeader(const std::vector<char>& data, const std::string& where) {
    using R = Result<PlyHeader>;
    PlyHeader header;
    std::size_t pos = 0;
    std::size_t lineNumber = 0;
    bool sawFormat = false;
    const std::size_t limit = std::min<std::size_t>(data.size(), 1 << 20);  // headers are small
    while (true) {
        const auto newline = std::find(data.begin() + static_cast<std::ptrdiff_t>(pos),
                                       data.begin() + static_cast<std::ptrdiff_t>(limit), '\n');
        if (newline == data.begin() + static_cast<std::ptrdiff_t>(limit))
            return R::failure("PLY header is truncated (no end_header)", where);
        std::string_view line(data.data() + pos, static_cast<std::size_t>(newline - data.begin()) - pos);
        pos = static_cast<std::size_t>(newline - data.begin()) + 1;
        ++lineNumber;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);

        Tokens tokens(line.data(), line.data() + line.size());
        const std::string_view keyword = tokens.next();
        const std::string at = "PLY header line " + std::to_string(lineNumber) + ": ";
        if (lineNumber == 1) {
            if (keyword != "ply") return R::failure("not a PLY file", where);
            continue;
        }
        if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
        if (keyword == "end_header") break;
        if (keyword == "format") {
            const std::string_view kind = tokens.next();
            if (kind == "binary_little_endian") header.encoding = PlyEncoding::BinaryLittle;
            else if (kind == "binary_big_endian") header.encoding = PlyEncoding::BinaryBig;
            else if (kind == "ascii") header.encoding = PlyEncoding::Ascii;
            else return R::failure(at + "unknown format '" + std::string(kind) + "'", where);
            sawFormat = true;
        } else if (keyword == "element") {
            PlyElement element;
            element.name = std::string(tokens.next());
            if (element.name.empty() || !parseNumber(tokens.next(), element.count))
                return R::failure(at + "malformed element line", where);
            header.elements.push_back(std::move(element));
        } else if (keyword == "property") {
            if (header.elements.empty()) return R::failure(at + "property before any element", where);
            PlyProperty property;
            std::string_view typeName = tokens.next();
            if (typeName == "list") {
                property.list = true;
                const auto countType = plyTypeFromName(tokens.next());
                if (!countType || *countType == PlyType::Float32 || *countType == PlyType::Float64)
                    return R::failure(at + "bad list count type", where);
                property.countType = *countType;
                typeName = tokens.next();
            }
            const auto type = plyTypeFromName(typeName);
            if (!type) return R::failure(at + "unknown property type '" + std::string(typeName) + "'", where);
            property.type = *type;
            property.name = std::string(tokens.next());
            if (property.name.empty()) return R::failure(at + "property without a name", where);
            header.elements.back().properties.push_back(std::move(property));
        } else {
            return R::failure(at + "unknown keyword '" + std::string(keyword) + "'", where);
        }
    }
    if (!sawFormat) return R::failure("PLY header has no format line", where);
    header.dataOffset = pos;
    return header;
}

bool isFaceIndexList(const PlyElement& element, const PlyProperty& p) {
    return element.name == "face" && p.list && (p.name == "vertex_indices" || p.name == "vertex_index");
}

/// Smallest number of bytes (binary) or characters (ASCII) one acceptable item of the element
/// occupies (a face needs at least three indices).
std::uint64_t minimumItemSize(const PlyElement& element, bool ascii) {
    std::uint64_t size = 0;
    for (const auto& p : element.properties) {
        size += ascii ? 2 : (p.list ? plyTypeSize(p.countType) : plyTypeSize(p.type));
        if (isFaceIndexList(element, p)) size += 3 * (ascii ? 2 : plyTypeSize(p.type));
    }
    return std::max<std::uint64_t>(size, 1);
}

template <class Source>
Result<TriangleMesh> readPlyBody(const PlyHeader& header, Source& source, const std::string& where) {
    using R = Result<TriangleMesh>;
    const bool ascii = header.encoding == PlyEncoding::Ascii;
    TriangleMesh mesh;
    bool sawVertices = false, sawFaces = false;
    std::vector<double> values;
    std::vector<std::uint32_t> polygon;

    for (const auto& element : header.elements) {
        // Every item needs at least this many bytes, so a count too large for the file is rejected
        // before anything is allocated for it.
        const std::uint64_t minimum = minimumItemSize(element, ascii);
        if (element.count > source.remaining() / minimum)
            return R::failure("PLY element '" + element.name + "' claims " + std::to_string(element.count) +
                                  " items, more than the " + sizeText(source.remaining()) + " left in the file hold (truncated?)",
                              where);
        const std::string itemText = "PLY " + element.name + " ";
        const auto truncated = [&](std::uint64_t item) {
            return R::failure(itemText + std::to_string(item) + ": file is truncated or malformed", where);
        };

        if (element.name == "vertex" && !sawVertices) {
            sawVertices = true;
            int x = -1, y = -1, z = -1, nx = -1, ny = -1, nz = -1;
            for (std::size_t i = 0; i < element.properties.size(); ++i) {
                const auto& p = element.properties[i];
                const int index = static_cast<int>(i);
                if (p.list) continue;
                if (p.name == "x") x = index;
                else if (p.name == "y") y = index;
                else if (p.name == "z") z = index;
                else if (p.name == "nx") nx = index;
                else if (p.name == "ny") ny = index;
                else if (p.name == "nz") nz = index;
            }
            if (x < 0 || y < 0 || z < 0) return R::failure("PLY vertex element has no x, y, z properties", where);
            const bool normals = nx >= 0 && ny >= 0 && nz >= 0;
            mesh.positions.resize(element.count);
            if (normals) mesh.normals.resize(element.count);
            values.resize(element.properties.size());
            for (std::uint64_t item = 0; item < element.count; ++item) {
                for (std::size_t i = 0; i < element.properties.size(); ++i) {
                    const auto& p = element.properties[i];
                    if (!p.list) {
                        if (!source.read(p.type, values[i])) return truncated(item);
                        continue;
                    }
                    double count = 0, ignored = 0;
                    if (!source.read(p.countType, count) || count < 0) return truncated(item);
                    for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(count); ++k)
                        if (!source.read(p.type, ignored)) return truncated(item);
                }
                const auto at = [&values](int i) { return static_cast<float>(values[static_cast<std::size_t>(i)]); };
                mesh.positions[item] = {at(x), at(y), at(z)};
                if (normals) mesh.normals[item] = {at(nx), at(ny), at(nz)};
            }
        } else if (element.name == "face" && !sawFaces) {
            sawFaces = true;
            int indexProperty = -1;
            for (std::size_t i = 0; i < element.properties.size(); ++i) {
                const auto& p = element.properties[i];
                if (isFaceIndexList(element, p)) indexProperty = static_cast<int>(i);
            }
            if (indexProperty < 0) return R::failure("PLY face element has no vertex_indices list", where);
            if (!sawVertices) return R::failure("PLY face element comes before the vertex element", where);
            mesh.triangles.reserve(element.count);
            const double vertexCount = static_cast<double>(mesh.positions.size());
            for (std::uint64_t item = 0; item < element.count; ++item) {
                for (std::size_t i = 0; i < element.properties.size(); ++i) {
                    const auto& p = element.properties[i];
                    double value = 0;
                    if (!p.list) {
                        if (!source.read(p.type, value)) return truncated(item);
                        continue;
                    }
                    double count = 0;
                    if (!source.read(p.countType, count) || count < 0) return truncated(item);
                    const bool indices = static_cast<int>(i) == indexProperty;
                    if (indices) polygon.clear();
                    for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(count); ++k) {
                        if (!source.read(p.type, value)) return truncated(item);
                        if (!indices) continue;
                        if (!(value >= 0 && value < vertexCount) || value != static_cast<double>(static_cast<std::uint64_t>(value)))
                            return R::failure(itemText + std::to_string(item) + ": vertex index " + std::to_string(value) +
                                                  " out of range (" + std::to_string(mesh.positions.size()) + " vertices)",
                                              where);
                        polygon.push_back(static_cast<std::uint32_t>(value));
                    }
                    if (!indices) continue;
                    if (polygon.size() < 3)
                        return R::failure(itemText + std::to_string(item) + " has " + std::to_string(polygon.size()) +
                                              " vertices",
                                          where);
                    for (std::size_t k = 2; k < polygon.size(); ++k)
                        mesh.triangles.push_back({polygon[0], polygon[k - 1], polygon[k]});
                }
            }
        } else {
            // Other elements (edges, materials...) are skipped value by value.
            for (std::uint64_t item = 0; item < element.count; ++item) {
                for (const auto& p : element.properties) {
                    double value = 0, count = 1;
                    if (p.list && (!source.read(p.countType, count) || count < 0)) return truncated(item);
                    for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(count); ++k)
                        if (!source.read(p.type, value)) return truncated(item);
                }
            }
        }
    }
    if (!sawVertices) return R::failure("PLY file has no vertex element", where);
    return mesh;
}

Result<TriangleMesh> readPly(const std::vector<char>& data, const std::string& where) {
    auto header = parsePlyHeader(data, where);
    if (!header) return Result<TriangleMesh>::failureFrom(header);
    const char* begin = data.data() + header->dataOffset;
    const char* end = data.data() + data.size();
    if (header->encoding == PlyEncoding::Ascii) {
        AsciiSource source(begin, end);
        return readPlyBody(*header, source, where);
    }
    BinarySource source(begin, end, header->encoding == PlyEncoding::BinaryBig);
    return readPlyBody(*header, source, where);
}

// --- STL ---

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

Result<TriangleMesh> readBinaryStl(const std::vector<char>& data, const std::string& where) {
    using R = Result<TriangleMesh>;
    if (data.size() < 84) return R::failure("binary STL is truncated (" + sizeText(data.size()) + ", header needs 84)", where);
    std::uint32_t count = 0;
    std::memcpy(&count, data.data() + 80, 4);
    if constexpr (!kLittleEndianHost) count = byteSwapped(count);
    const std::uint64_t needed = 84 + 50 * std::uint64_t{count};
    if (needed > data.size())
        return R::failure("binary STL is truncated: " + std::to_string(count) + " triangles need " + sizeText(needed) +
                              ", the file has " + sizeText(data.size()),
                          where);
    TriangleMesh mesh;
    mesh.triangles.reserve(count);
    PositionWelder welder(std::size_t{3} * count, mesh);
    const char* p = data.data() + 84;
    for (std::uint32_t i = 0; i < count; ++i, p += 50) {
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
    return mesh;
}

Result<TriangleMesh> readAsciiStl(const std::vector<char>& data, const std::string& where) {
    using R = Result<TriangleMesh>;
    Tokens tokens(data.data(), data.data() + data.size());
    TriangleMesh mesh;
    // Welding needs a bound up front: a vertex line has at least 13 characters ("vertex 0 0 0\n").
    PositionWelder welder(data.size() / 13 + 1, mesh);
    const auto fail = [&](const std::string& what) {
        return R::failure("ASCII STL line " + std::to_string(tokens.line()) + ": " + what, where);
    };
    if (tokens.next() != "solid") return fail("expected 'solid'");
    std::array<std::uint32_t, 3> t{};
    int corner = 0;
    bool ended = false;
    for (std::string_view token = tokens.next(); !token.empty(); token = tokens.next()) {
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
            ended = true;
            break;
        }
        // facet, normal (and its numbers), outer, loop, endloop and the solid's name are skipped.
    }
    if (!ended) return fail("file is truncated (no endsolid)");
    mesh.positions.shrink_to_fit();
    return mesh;
}

Result<TriangleMesh> readStl(const std::vector<char>& data, const std::string& where) {
    // Binary files may also start with "solid": trust the size first.
    if (data.size() >= 84) {
        std::uint32_t count = 0;
        std::memcpy(&count, data.data() + 80, 4);
        if constexpr (!kLittleEndianHost) count = byteSwapped(count);
        if (84 + 50 * std::uint64_t{count} == data.size()) return readBinaryStl(data, where);
    }
    const std::string_view head(data.data(), std::min<std::size_t>(data.size(), 5));
    if (head == "solid") {
        auto ascii = readAsciiStl(data, where);
        if (ascii || data.size() < 84) return ascii;
        auto binary = readBinaryStl(data, where);
        return binary ? binary : ascii;
    }
    return readBinaryStl(data, where);
}

// --- OBJ ---

Result<TriangleMesh> readObj(const std::vector<char>& data, const std::string& where) {
    using R = Result<TriangleMesh>;
    TriangleMesh mesh;
    std::vector<std::array<float, 3>> normalList;
    std::size_t texCoordCount = 0;
    // Per triangle corner: the normal index (or -1), resolved after reading.
    std::vector<std::int64_t> cornerNormals;
    bool allCornersHaveNormals = true;
    struct Corner {
        std::int64_t v, vt, vn;
    };
    std::vector<Corner> polygon;

    const char* p = data.data();
    const char* end = p + data.size();
    std::size_t lineNumber = 0;
    // Positive indices may refer forward; they are checked once everything is read. Negative ones
    // are relative to the elements defined so far.
    const auto resolve = [](std::int64_t index, std::size_t countSoFar) -> std::int64_t {
        if (index > 0) return index - 1;
        if (index < 0) return static_cast<std::int64_t>(countSoFar) + index;
        return -1;
    };
    while (p < end) {
        const char* lineEnd = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
        if (!lineEnd) lineEnd = end;
        ++lineNumber;
        Tokens tokens(p, lineEnd);
        p = lineEnd + 1;
        const std::string_view keyword = tokens.next();
        const auto fail = [&](const std::string& what) {
            return R::failure("OBJ line " + std::to_string(lineNumber) + ": " + what, where);
        };
        if (keyword.empty() || keyword.front() == '#') continue;
        if (keyword == "v" || keyword == "vn") {
            std::array<float, 3> v{};
            for (float& c : v)
                if (!parseNumber(tokens.next(), c)) return fail("bad coordinate");
            (keyword == "v" ? mesh.positions : normalList).push_back(v);
        } else if (keyword == "vt") {
            ++texCoordCount;
        } else if (keyword == "f") {
            polygon.clear();
            for (std::string_view token = tokens.next(); !token.empty(); token = tokens.next()) {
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
                polygon.push_back(c);
            }
            if (polygon.size() < 3) return fail("face with fewer than three vertices");
            for (std::size_t k = 2; k < polygon.size(); ++k) {
                const Corner* corners[3] = {&polygon[0], &polygon[k - 1], &polygon[k]};
                std::array<std::uint32_t, 3> t{};
                for (std::size_t j = 0; j < 3; ++j) {
                    if (corners[j]->v > std::numeric_limits<std::uint32_t>::max() - 1) return fail("vertex index too large");
                    t[j] = static_cast<std::uint32_t>(corners[j]->v);
                    cornerNormals.push_back(corners[j]->vn);
                    if (corners[j]->vn < 0) allCornersHaveNormals = false;
                }
                mesh.triangles.push_back(t);
            }
        }
        // Other statements (o, g, s, usemtl, mtllib, l, p...) do not affect the triangles.
    }

    const std::size_t vertexCount = mesh.positions.size();
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
        for (std::size_t k = 0; k < 3; ++k) {
            if (mesh.triangles[i][k] >= vertexCount)
                return R::failure("OBJ face " + std::to_string(i) + ": vertex index " + std::to_string(mesh.triangles[i][k] + 1) +
                                      " out of range (" + std::to_string(vertexCount) + " vertices)",
                                  where);
            const std::int64_t n = cornerNormals[3 * i + k];
            if (n >= static_cast<std::int64_t>(normalList.size()))
                return R::failure("OBJ face " + std::to_string(i) + ": normal index " + std::to_string(n + 1) +
                                      " out of range (" + std::to_string(normalList.size()) + " normals)",
                                  where);
        }
    }

    Result<TriangleMesh> result(TriangleMesh{});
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
    *result = std::move(mesh);
    return result;
}

// --- OFF ---

Result<TriangleMesh> readOff(const std::vector<char>& data, const std::string& where) {
    using R = Result<TriangleMesh>;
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
            p = lineEnd + 1;
            Tokens probe = out;
            if (!probe.next().empty()) return true;
        }
        return false;
    };
    const auto fail = [&](const std::string& what) { return R::failure("OFF line " + std::to_string(lineNumber) + ": " + what, where); };
    Tokens tokens(p, p);
    if (!nextLine(tokens)) return R::failure("empty OFF file", where);
    std::string_view first = tokens.next();
    if (first != "OFF") return fail("not an OFF file (expected the keyword OFF, got '" + std::string(first) + "')");
    std::string_view countToken = tokens.next();  // counts may follow on the same line
    if (countToken.empty()) {
        if (!nextLine(tokens)) return fail("missing vertex and face counts");
        countToken = tokens.next();
    }
    std::uint64_t vertexCount = 0, faceCount = 0;
    if (!parseNumber(countToken, vertexCount) || !parseNumber(tokens.next(), faceCount)) return fail("bad vertex or face count");
    // Each vertex and face needs at least a few bytes: reject counts the file cannot hold.
    if (vertexCount > data.size() / 2 || faceCount > data.size() / 2 || vertexCount > 0xffffffffull)
        return fail("counts " + std::to_string(vertexCount) + " vertices, " + std::to_string(faceCount) + " faces exceed the file size");
    TriangleMesh mesh;
    mesh.positions.resize(vertexCount);
    for (auto& v : mesh.positions) {
        if (!nextLine(tokens)) return fail("file ends before vertex " + std::to_string(&v - mesh.positions.data()));
        for (float& c : v)
            if (!parseNumber(tokens.next(), c) || !std::isfinite(c)) return fail("bad coordinate");
    }
    std::vector<std::uint32_t> polygon;
    for (std::uint64_t f = 0; f < faceCount; ++f) {
        if (!nextLine(tokens)) return fail("file ends before face " + std::to_string(f));
        std::uint64_t n = 0;
        if (!parseNumber(tokens.next(), n) || n < 3 || n > vertexCount) return fail("bad polygon size");
        polygon.clear();
        for (std::uint64_t k = 0; k < n; ++k) {
            std::uint64_t index = 0;
            if (!parseNumber(tokens.next(), index)) return fail("bad vertex index");
            if (index >= vertexCount) return fail("vertex index " + std::to_string(index) + " out of range");
            polygon.push_back(static_cast<std::uint32_t>(index));
        }
        for (std::size_t k = 1; k + 1 < polygon.size(); ++k) mesh.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
    }
    return mesh;
}

}  // namespace

Result<MeshFormat> meshFormatFromPath(const std::filesystem::path& path) {
    const std::string ext = lowerExtension(path);
    if (ext == ".ply") return MeshFormat::Ply;
    if (ext == ".stl") return MeshFormat::Stl;
    if (ext == ".obj") return MeshFormat::Obj;
    if (ext == ".off") return MeshFormat::Off;
    return Result<MeshFormat>::failure(
        "unknown mesh format '" + ext + "' (expected .ply, .stl, .obj or .off)", path.string());
}

Status writeMesh(const TriangleMesh& mesh, const std::filesystem::path& path) {
    const auto format = meshFormatFromPath(path);
    if (!format) return Status::failureFrom(format);
    return writeMesh(mesh, path, *format);
}

Status writeMesh(const TriangleMesh& mesh, const std::filesystem::path& path, MeshFormat format) {
    const std::string where = path.string();
    if (auto ok = checkWritable(mesh, where); !ok) return ok;
    if (mesh.positions.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        return Status::failure("too many vertices for a mesh file", where);
    if (format == MeshFormat::Stl && mesh.triangles.size() > std::numeric_limits<std::uint32_t>::max())
        return Status::failure("too many triangles for binary STL", where);

    AtomicFile file(path);
    if (auto opened = file.open(); !opened) return opened;
    ChunkWriter out(file);
    switch (format) {
        case MeshFormat::Ply: writePly(mesh, out); break;
        case MeshFormat::Stl: writeStl(mesh, out); break;
        case MeshFormat::Obj: writeObj(mesh, out); break;
        case MeshFormat::Off: writeOff(mesh, out); break;
    }
    out.flush();
    return file.commit();
}

Result<TriangleMesh> readMesh(const std::filesystem::path& path) {
    const std::string where = path.string();
    auto data = readWholeFile(path, where);
    if (!data) return Result<TriangleMesh>::failureFrom(data);
    if (data->empty()) return Result<TriangleMesh>::failure("file is empty", where);

    const std::string_view head(data->data(), std::min<std::size_t>(data->size(), 4));
    if (head == "ply\n" || head == "ply\r") return readPly(*data, where);
    const std::string ext = lowerExtension(path);
    if (ext == ".ply") return Result<TriangleMesh>::failure("not a PLY file (no 'ply' magic line)", where);
    if (ext == ".stl") return readStl(*data, where);
    if (ext == ".obj") return readObj(*data, where);
    if (ext == ".off" || head == "OFF\n" || head == "OFF ") return readOff(*data, where);
    if (data->size() >= 84) {
        std::uint32_t count = 0;
        std::memcpy(&count, data->data() + 80, 4);
        if constexpr (!kLittleEndianHost) count = byteSwapped(count);
        if (84 + 50 * std::uint64_t{count} == data->size()) return readBinaryStl(*data, where);
    }
    return Result<TriangleMesh>::failure("unknown mesh format '" + ext + "' (expected .ply, .stl, .obj or .off)", where);
}

}  // namespace isolab::geom
