// PLY (Turk 1994; the Stanford format): binary little-endian with float xyz written; ASCII and both
// binary byte orders read. Elements and properties other than vertex x/y/z(/nx/ny/nz), the vertex
// colours and the face index list are skipped with a warning naming them.
#include <cmath>
#include <optional>

#include "io/MeshIOCommon.h"
#include "isolab/geom/Srgb.h"

namespace isolab::geom::detail {

void writePly(const TriangleMesh& mesh, ChunkWriter& out, PlyColours colourEncoding) {
    const bool normals = mesh.hasNormals();
    const bool colours = mesh.hasColours();
    const bool srgb8 = colourEncoding == PlyColours::Srgb8;
    std::string header = "ply\nformat binary_little_endian 1.0\ncomment Isolab: LPS mm\n";
    if (colours) header += srgb8 ? "comment Isolab: vertex colours 8-bit sRGB\n" : "comment Isolab: vertex colours linear RGB\n";
    header += "element vertex " + std::to_string(mesh.positions.size()) + "\n";
    header += "property float x\nproperty float y\nproperty float z\n";
    if (normals) header += "property float nx\nproperty float ny\nproperty float nz\n";
    if (colours) header += srgb8 ? "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                                 : "property float red\nproperty float green\nproperty float blue\n";
    header += "element face " + std::to_string(mesh.triangles.size()) + "\n";
    header += "property list uchar int vertex_indices\nend_header\n";
    out.text(header);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        for (float v : mesh.positions[i]) out.little(v);
        if (normals)
            for (float v : mesh.normals[i]) out.little(v);
        if (colours && srgb8)
            for (std::uint8_t v : srgbBytesFromLinear(mesh.colours[i])) out.little(v);
        else if (colours)
            for (float v : mesh.colours[i]) out.little(v);
    }
    for (const auto& t : mesh.triangles) {
        out.little(std::uint8_t{3});
        for (std::uint32_t v : t) out.little(static_cast<std::int32_t>(v));
    }
}

namespace {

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
    /// What is left after the last element, for the warning (empty: nothing).
    std::string leftOver() const { return remaining() ? sizeText(remaining()) : std::string(); }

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
    std::string leftOver() {
        const std::string_view token = m_tokens.next();
        return token.empty() ? std::string() : "text from data line " + std::to_string(m_tokens.line()) + " (" + quoteLine(token) + ")";
    }

private:
    Tokens m_tokens;
};

/// A list's item count: a whole number, not negative (a fractional count means the header does not
/// describe the data).
bool validCount(double count) { return count >= 0 && count == std::floor(count) && count < 1e12; }

struct PlyHeader {
    PlyEncoding encoding = PlyEncoding::BinaryLittle;
    std::vector<PlyElement> elements;
    std::size_t dataOffset = 0;
};

Result<PlyHeader> parsePlyHeader(const std::vector<char>& data, ReadNotes& notes) {
    PlyHeader header;
    std::size_t pos = 0;
    std::size_t lineNumber = 0;
    bool sawFormat = false;
    const std::size_t limit = std::min<std::size_t>(data.size(), 1 << 20);  // headers are small
    while (true) {
        const auto newline = std::find(data.begin() + static_cast<std::ptrdiff_t>(pos),
                                       data.begin() + static_cast<std::ptrdiff_t>(limit), '\n');
        if (newline == data.begin() + static_cast<std::ptrdiff_t>(limit))
            return notes.fail<PlyHeader>("PLY header is truncated (no end_header)");
        std::string_view line(data.data() + pos, static_cast<std::size_t>(newline - data.begin()) - pos);
        pos = static_cast<std::size_t>(newline - data.begin()) + 1;
        ++lineNumber;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);

        Tokens tokens(line.data(), line.data() + line.size());
        const std::string_view keyword = tokens.next();
        const std::string at = "PLY header line " + std::to_string(lineNumber) + ": ";
        if (lineNumber == 1) {
            if (keyword != "ply") return notes.fail<PlyHeader>("not a PLY file");
            continue;
        }
        if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
        if (keyword == "end_header") break;
        if (keyword == "format") {
            const std::string_view kind = tokens.next();
            if (kind == "binary_little_endian") header.encoding = PlyEncoding::BinaryLittle;
            else if (kind == "binary_big_endian") header.encoding = PlyEncoding::BinaryBig;
            else if (kind == "ascii") header.encoding = PlyEncoding::Ascii;
            else return notes.fail<PlyHeader>(at + "unknown format '" + std::string(kind) + "'");
            sawFormat = true;
        } else if (keyword == "element") {
            PlyElement element;
            element.name = std::string(tokens.next());
            if (element.name.empty() || !parseNumber(tokens.next(), element.count))
                return notes.fail<PlyHeader>(at + "malformed element line");
            header.elements.push_back(std::move(element));
        } else if (keyword == "property") {
            if (header.elements.empty()) return notes.fail<PlyHeader>(at + "property before any element");
            PlyProperty property;
            std::string_view typeName = tokens.next();
            if (typeName == "list") {
                property.list = true;
                const auto countType = plyTypeFromName(tokens.next());
                if (!countType || *countType == PlyType::Float32 || *countType == PlyType::Float64)
                    return notes.fail<PlyHeader>(at + "bad list count type");
                property.countType = *countType;
                typeName = tokens.next();
            }
            const auto type = plyTypeFromName(typeName);
            if (!type) return notes.fail<PlyHeader>(at + "unknown property type '" + std::string(typeName) + "'");
            property.type = *type;
            property.name = std::string(tokens.next());
            if (property.name.empty()) return notes.fail<PlyHeader>(at + "property without a name");
            header.elements.back().properties.push_back(std::move(property));
        } else {
            // Some writers put free text in the header without "comment" (Blender 2.4x:
            // "Created by Blender3D 247 - www.blender.org ..."): other readers skip it, so do we.
            notes.warn(at + "skipped a line that is not PLY header syntax: " + quoteLine(line));
        }
    }
    if (!sawFormat) return notes.fail<PlyHeader>("PLY header has no format line");
    header.dataOffset = pos;
    return header;
}

bool isFaceIndexList(const PlyElement& element, const PlyProperty& p) {
    return element.name == "face" && p.list && (p.name == "vertex_indices" || p.name == "vertex_index");
}

/// Smallest number of bytes (binary) or characters (ASCII) one acceptable item of the element
/// occupies.
std::uint64_t minimumItemSize(const PlyElement& element, bool ascii) {
    std::uint64_t size = 0;
    for (const auto& p : element.properties) size += ascii ? 2 : (p.list ? plyTypeSize(p.countType) : plyTypeSize(p.type));
    return std::max<std::uint64_t>(size, 1);
}

/// Types a colour component is read from: 8- and 16-bit code values, floats.
bool isColourType(PlyType t) {
    return t == PlyType::UInt8 || t == PlyType::UInt16 || t == PlyType::Float32 || t == PlyType::Float64;
}

/// A colour component as linear RGB in [0, 1]: integer code values are sRGB-encoded (decoded through
/// a table for 8 bits), floats are linear; out-of-range values are clamped and counted.
float linearColour(PlyType type, double value, std::uint64_t& clamped) {
    static const std::array<float, 256> kFromByte = [] {
        std::array<float, 256> table{};
        for (int b = 0; b < 256; ++b) table[static_cast<std::size_t>(b)] = linearFromSrgbByte(static_cast<std::uint8_t>(b));
        return table;
    }();
    const double top = type == PlyType::UInt8 ? 255 : type == PlyType::UInt16 ? 65535 : 1;
    if (!(value >= 0 && value <= top)) {
        ++clamped;
        value = value > top ? top : 0;  // NaN: 0
    }
    if (type == PlyType::UInt8 && value == std::floor(value)) return kFromByte[static_cast<std::size_t>(value)];
    if (type == PlyType::UInt8 || type == PlyType::UInt16) return static_cast<float>(linearFromSrgb(value / top));
    return static_cast<float>(value);
}

std::string joinNames(const std::vector<std::string>& names) {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
}

template <class Source>
Result<TriangleMesh> readPlyBody(const PlyHeader& header, Source& source, ReadNotes& notes) {
    const bool ascii = header.encoding == PlyEncoding::Ascii;
    TriangleMesh mesh;
    bool sawVertices = false, sawFaces = false;
    FaceTally tally;
    FaceTriangulator triangulator;
    std::vector<double> values;
    std::vector<std::uint32_t> polygon;
    std::vector<std::string> skippedElements;

    for (const auto& element : header.elements) {
        // Every item needs at least this many bytes, so a count too large for the file is rejected
        // before anything is allocated for it.
        const std::uint64_t minimum = minimumItemSize(element, ascii);
        if (element.count > source.remaining() / minimum)
            return notes.fail("PLY element '" + element.name + "' claims " + std::to_string(element.count) +
                              " items, more than the " + sizeText(source.remaining()) + " left in the file hold (truncated?)");
        const std::string itemText = "PLY " + element.name + " ";
        const auto truncated = [&](std::uint64_t item) {
            return notes.fail(itemText + std::to_string(item) + ": file is truncated or malformed");
        };
        const auto badCount = [&](std::uint64_t item, double count) {
            return notes.fail(itemText + std::to_string(item) + ": list count " + std::to_string(count) +
                              " is not a whole number of items (the header does not describe the data)");
        };
        // Reads one item's values; list items go to @p listItems when given (else are dropped).
        const auto readItem = [&](std::uint64_t item, int listProperty, std::vector<std::uint32_t>* listItems,
                                  double listLimit) -> std::optional<Result<TriangleMesh>> {
            for (std::size_t i = 0; i < element.properties.size(); ++i) {
                const auto& p = element.properties[i];
                if (!p.list) {
                    if (!source.read(p.type, values[i])) return truncated(item);
                    continue;
                }
                double count = 0, value = 0;
                if (!source.read(p.countType, count)) return truncated(item);
                if (!validCount(count)) return badCount(item, count);
                const bool keep = listItems && static_cast<int>(i) == listProperty;
                if (keep) listItems->clear();
                for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(count); ++k) {
                    if (!source.read(p.type, value)) return truncated(item);
                    if (!keep) continue;
                    if (!(value >= 0 && value < listLimit) || value != std::floor(value))
                        return notes.fail(itemText + std::to_string(item) + ": vertex index " + std::to_string(value) +
                                          " out of range (" + std::to_string(mesh.positions.size()) + " vertices)");
                    listItems->push_back(static_cast<std::uint32_t>(value));
                }
            }
            return std::nullopt;
        };
        values.assign(element.properties.size(), 0.0);

        if (element.name == "vertex" && !sawVertices) {
            sawVertices = true;
            int x = -1, y = -1, z = -1, nx = -1, ny = -1, nz = -1, red = -1, green = -1, blue = -1;
            for (std::size_t i = 0; i < element.properties.size(); ++i) {
                const auto& p = element.properties[i];
                const int index = static_cast<int>(i);
                int* slot = nullptr;
                if (!p.list) {
                    if (p.name == "x") slot = &x;
                    else if (p.name == "y") slot = &y;
                    else if (p.name == "z") slot = &z;
                    else if (p.name == "nx") slot = &nx;
                    else if (p.name == "ny") slot = &ny;
                    else if (p.name == "nz") slot = &nz;
                    else if ((p.name == "red" || p.name == "diffuse_red") && red < 0) slot = &red;
                    else if ((p.name == "green" || p.name == "diffuse_green") && green < 0) slot = &green;
                    else if ((p.name == "blue" || p.name == "diffuse_blue") && blue < 0) slot = &blue;
                }
                if (slot) *slot = index;
            }
            if (x < 0 || y < 0 || z < 0) return notes.fail("PLY vertex element has no x, y, z properties");
            const bool normals = nx >= 0 && ny >= 0 && nz >= 0;
            bool colours = red >= 0 && green >= 0 && blue >= 0;
            for (int c : {red, green, blue})
                if (c >= 0 && !isColourType(element.properties[static_cast<std::size_t>(c)].type)) colours = false;
            // What is not kept, in the header's order.
            std::vector<std::string> unused;
            for (std::size_t i = 0; i < element.properties.size(); ++i) {
                const auto& p = element.properties[i];
                const int index = static_cast<int>(i);
                if (index == x || index == y || index == z) continue;
                if (normals && (index == nx || index == ny || index == nz)) continue;
                const bool colour = index == red || index == green || index == blue;
                if (colours && colour) continue;
                unused.push_back(colour && !isColourType(p.type) ? p.name + " (a signed or 32-bit integer colour)" : p.name);
            }
            if (!unused.empty() && element.count > 0) notes.warn("PLY vertex properties not kept: " + joinNames(unused));
            mesh.positions.resize(element.count);
            if (normals) mesh.normals.resize(element.count);
            if (colours) mesh.colours.resize(element.count);
            std::uint64_t clamped = 0;
            for (std::uint64_t item = 0; item < element.count; ++item) {
                if (auto failed = readItem(item, -1, nullptr, 0)) return std::move(*failed);
                const auto at = [&](int i) { return static_cast<float>(values[static_cast<std::size_t>(i)]); };
                mesh.positions[item] = {at(x), at(y), at(z)};
                if (normals) mesh.normals[item] = {at(nx), at(ny), at(nz)};
                if (colours) {
                    const auto colour = [&](int i) {
                        return linearColour(element.properties[static_cast<std::size_t>(i)].type, values[static_cast<std::size_t>(i)], clamped);
                    };
                    mesh.colours[item] = {colour(red), colour(green), colour(blue)};
                }
            }
            if (clamped)
                notes.warn("PLY vertex colours: " + std::to_string(clamped) + " components outside [0, 1] (or not numbers) clamped");
        } else if (element.name == "face" && !sawFaces) {
            sawFaces = true;
            int indexProperty = -1;
            std::vector<std::string> unused;
            for (std::size_t i = 0; i < element.properties.size(); ++i) {
                const auto& p = element.properties[i];
                if (indexProperty < 0 && isFaceIndexList(element, p)) indexProperty = static_cast<int>(i);
                else unused.push_back(p.name);
            }
            if (indexProperty < 0) return notes.fail("PLY face element has no vertex_indices list");
            if (!sawVertices) return notes.fail("PLY face element comes before the vertex element");
            if (!unused.empty() && element.count > 0) notes.warn("PLY face properties not kept: " + joinNames(unused));
            mesh.triangles.reserve(element.count);
            const double vertexCount = static_cast<double>(mesh.positions.size());
            for (std::uint64_t item = 0; item < element.count; ++item) {
                if (auto failed = readItem(item, indexProperty, &polygon, vertexCount)) return std::move(*failed);
                for (const auto& t : triangulator.split(polygon, mesh.positions, tally))
                    mesh.triangles.push_back({polygon[t[0]], polygon[t[1]], polygon[t[2]]});
            }
        } else {
            // Other elements (edges, materials, a second vertex list...) are skipped value by value.
            if (element.count > 0) skippedElements.push_back(element.name + " (" + std::to_string(element.count) + ")");
            for (std::uint64_t item = 0; item < element.count; ++item)
                if (auto failed = readItem(item, -1, nullptr, 0)) return std::move(*failed);
        }
    }
    if (!sawVertices) return notes.fail("PLY file has no vertex element");
    if (!skippedElements.empty()) notes.warn("PLY elements skipped: " + joinNames(skippedElements));
    tally.report(notes);
    if (const std::string left = source.leftOver(); !left.empty()) notes.warn("ignored " + left + " after the last PLY element");
    return notes.finish(std::move(mesh), "PLY");
}

}  // namespace

Result<TriangleMesh> readPly(const std::vector<char>& data, const std::string& where) {
    ReadNotes notes(where);
    auto header = parsePlyHeader(data, notes);
    if (!header) return Result<TriangleMesh>::failureFrom(header);
    const char* begin = data.data() + header->dataOffset;
    const char* end = data.data() + data.size();
    if (header->encoding == PlyEncoding::Ascii) {
        AsciiSource source(begin, end);
        return readPlyBody(*header, source, notes);
    }
    BinarySource source(begin, end, header->encoding == PlyEncoding::BinaryBig);
    return readPlyBody(*header, source, notes);
}

}  // namespace isolab::geom::detail
