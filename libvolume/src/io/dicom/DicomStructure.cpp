#include "io/dicom/DicomStructure.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <algorithm>
#include <iterator>
#include <optional>
#include <system_error>
#include <vector>

namespace isolab::volume::dicom {
namespace {

struct Walker {
    const unsigned char* data = nullptr;
    uint64_t size = 0;
    bool explicitVr = true;
    bool bigEndian = false;
    std::string error;  ///< the first problem found
    bool fatal = false;  ///< the problem is one GDCM asserts on
    int64_t elements = 0;  ///< explicit VR elements read with a valid VR

    uint16_t u16(uint64_t at, bool big) const { return big ? uint16_t(data[at] << 8 | data[at + 1]) : uint16_t(data[at] | data[at + 1] << 8); }
    uint32_t u32(uint64_t at, bool big) const {
        return big ? (uint32_t(data[at]) << 24 | uint32_t(data[at + 1]) << 16 | uint32_t(data[at + 2]) << 8 | data[at + 3])
                   : (uint32_t(data[at + 3]) << 24 | uint32_t(data[at + 2]) << 16 | uint32_t(data[at + 1]) << 8 | data[at]);
    }
    static std::string hex(uint16_t v) {
        static const char* digits = "0123456789abcdef";
        std::string s(4, '0');
        for (int n = 3; n >= 0; --n, v = uint16_t(v >> 4)) s[static_cast<std::size_t>(n)] = digits[v & 0xf];
        return s;
    }
    static std::string tagText(uint16_t g, uint16_t e) {
        std::string s(1, '(');  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "(" + ...
        s.append(hex(g)).append(1, ',').append(hex(e)).append(1, ')');
        return s;
    }

    bool fail(const std::string& message) {
        error = message;
        return false;
    }
    /// A malformation GDCM's parser asserts on (found by fuzzing): always refused.
    bool failFatal(const std::string& message) {
        fatal = true;
        return fail(message);
    }

    static bool longForm(const char* vr) {
        static const char* const kLong[] = {"OB", "OW", "OF", "OD", "OL", "OV", "SQ", "UC", "UR", "UT", "UN", "SV", "UV"};
        for (const char* v : kLong)
            if (vr[0] == v[0] && vr[1] == v[1]) return true;
        return false;
    }
    static bool upper(unsigned char c) { return c >= 'A' && c <= 'Z'; }
    /// One of the VRs of PS3.5 6.2 (GDCM asserts on any other in an explicit VR file meta header).
    static bool knownVr(const unsigned char* vr) {
        static const char* const kVrs[] = {"AE", "AS", "AT", "CS", "DA", "DS", "DT", "FL", "FD", "IS", "LO", "LT", "OB", "OD", "OF", "OL", "OV",
                                           "OW", "PN", "SH", "SL", "SQ", "SS", "ST", "SV", "TM", "UC", "UI", "UL", "UN", "UR", "US", "UT", "UV"};
        for (const char* v : kVrs)
            if (vr[0] == static_cast<unsigned char>(v[0]) && vr[1] == static_cast<unsigned char>(v[1])) return true;
        return false;
    }

    /// Walks the elements in [at, end) (end = size for the top level or an undefined length: then
    /// a delimiter ends it). Stops at top-level Pixel Data. Sets `at` to where it stopped.
    bool walkDataSet(uint64_t& at, uint64_t end, bool undefinedLength, int depth, bool topLevel, bool& sawPixelData) {
        if (depth > 16) return fail("sequences nested more than 16 deep");
        while (at < end) {
            if (at + 8 > end) return fail("the header is truncated (the file ends inside an element's header)");
            const uint16_t group = u16(at, bigEndian), element = u16(at + 2, bigEndian);
            if (group == 0xfeff && element == 0x00e0) return fail("an item tag in the wrong byte order (byte-swapped sequence)");
            if (group == 0xfffe) {
                if (element == 0xe00d && undefinedLength) {  // item delimiter: ends an undefined-length item
                    at += 8;
                    return true;
                }
                return fail("an item or delimiter " + tagText(group, element) + " where an element was expected");
            }
            if (group == 0x0002 && topLevel) return failFatal("a file meta element " + tagText(group, element) + " inside the data set");
            uint64_t valueAt;
            uint32_t length;
            bool sequence = false;
            if (explicitVr) {
                const char vr[2] = {static_cast<char>(data[at + 4]), static_cast<char>(data[at + 5])};
                if (!upper(data[at + 4]) || !upper(data[at + 5]) || !knownVr(data + at + 4)) {
                    // GDCM reads a data set whose first element has no VR as implicit (mixed
                    // writers); a VR that is not one after valid ones makes its parser assert.
                    const std::string message = "element " + tagText(group, element) + " has no valid VR (the data set is damaged)";
                    return elements > 0 ? failFatal(message) : fail(message);
                }
                ++elements;
                if (longForm(vr)) {
                    if (at + 12 > end) return fail("the header is truncated (the file ends inside an element's header)");
                    length = u32(at + 8, bigEndian);
                    valueAt = at + 12;
                } else {
                    length = u16(at + 6, bigEndian);
                    valueAt = at + 8;
                }
                sequence = vr[0] == 'S' && vr[1] == 'Q';
            } else {
                length = u32(at + 4, bigEndian);
                valueAt = at + 8;
            }
            if (topLevel && group == 0x7fe0 && element == 0x0010) {
                sawPixelData = true;
                at = valueAt;
                return true;  // the pixel data's value is checked by the pixel reader
            }
            if (length == 0xffffffffu) {
                // Undefined length: a sequence (SQ, or UN / implicit VR holding one).
                at = valueAt;
                if (!walkItems(at, end, depth)) return false;
                continue;
            }
            if (valueAt + length > end)
                return fail("the header is truncated: element " + tagText(group, element) + " needs " + std::to_string(length) +
                            " bytes, " + std::to_string(end - valueAt) + " are left");
            if (sequence) {
                uint64_t inner = valueAt;
                if (!walkItemsDefined(inner, valueAt + length, depth)) return false;
            }
            at = valueAt + length;
        }
        if (undefinedLength) return fail("the header is truncated (an item without its delimiter)");
        return true;
    }

    /// Items of an undefined-length sequence, up to the sequence delimiter.
    bool walkItems(uint64_t& at, uint64_t end, int depth) {
        while (true) {
            if (at + 8 > end) return fail("the header is truncated (a sequence without its delimiter)");
            const uint16_t group = u16(at, bigEndian), element = u16(at + 2, bigEndian);
            const uint32_t length = u32(at + 4, bigEndian);
            at += 8;
            if (group == 0xfffe && element == 0xe0dd) return true;
            if (group != 0xfffe || element != 0xe000) return fail("a sequence holds " + tagText(group, element) + " where an item was expected");
            if (!walkItem(at, end, length, depth)) return false;
        }
    }

    /// Items of a defined-length sequence [at, end).
    bool walkItemsDefined(uint64_t& at, uint64_t end, int depth) {
        while (at < end) {
            if (at + 8 > end) return fail("a sequence's items do not fit its length");
            const uint16_t group = u16(at, bigEndian), element = u16(at + 2, bigEndian);
            const uint32_t length = u32(at + 4, bigEndian);
            at += 8;
            if (group == 0xfffe && element == 0xe0dd) return true;  // tolerated
            if (group != 0xfffe || element != 0xe000) return fail("a sequence holds " + tagText(group, element) + " where an item was expected");
            if (!walkItem(at, end, length, depth)) return false;
        }
        return true;
    }

    bool walkItem(uint64_t& at, uint64_t end, uint32_t length, int depth) {
        bool unused = false;
        if (length == 0xffffffffu) return walkDataSet(at, end, true, depth + 1, false, unused);
        if (at + length > end) return fail("the header is truncated: an item needs " + std::to_string(length) + " bytes, " + std::to_string(end - at) + " are left");
        uint64_t inner = at;
        if (!walkDataSet(inner, at + length, false, depth + 1, false, unused)) return false;
        at += length;
        return true;
    }
};

}  // namespace

namespace {

/// Walks the header in `bytes` (the file's first bytes; `complete` when they are the whole file).
/// @return Ok, a failure, or nullopt when the walk ran past the bytes read (read more and retry).
std::optional<Status> walkHeader(const std::vector<unsigned char>& bytes, bool complete, const std::string& where) {
    Walker w;
    w.data = bytes.data();
    w.size = bytes.size();
    uint64_t at = 0;
    const bool preamble = w.size >= 132 && std::memcmp(w.data + 128, "DICM", 4) == 0;
    if (preamble) at = 132;
    // File meta group: explicit VR little endian (implicit in some old writers).
    std::string syntax;
    while (at + 8 <= w.size && w.u16(at, false) == 0x0002) {
        const uint16_t element = w.u16(at + 2, false);
        const bool explicitVr = Walker::upper(w.data[at + 4]) && Walker::upper(w.data[at + 5]);
        if (explicitVr && !Walker::knownVr(w.data + at + 4))
            return Status::failure("the file meta header is malformed: element " + Walker::tagText(0x0002, element) + " has VR '" +
                                       std::string(reinterpret_cast<const char*>(w.data + at + 4), 2) + "', which is not a DICOM VR",
                                   where);
        uint64_t valueAt;
        uint32_t length;
        if (explicitVr && Walker::longForm(reinterpret_cast<const char*>(w.data + at + 4))) {
            if (at + 12 > w.size) return complete ? std::optional<Status>(Status::failure("the file meta header is truncated", where)) : std::nullopt;
            length = w.u32(at + 8, false);
            valueAt = at + 12;
        } else if (explicitVr) {
            length = w.u16(at + 6, false);
            valueAt = at + 8;
        } else {
            length = w.u32(at + 4, false);
            valueAt = at + 8;
        }
        if (length == 0xffffffffu) return Status::failure("the file meta header is malformed (an element of undefined length)", where);
        if (valueAt + length > w.size) return complete ? std::optional<Status>(Status::failure("the file meta header is truncated", where)) : std::nullopt;
        if (element == 0x0010) syntax.assign(reinterpret_cast<const char*>(w.data + valueAt), length);
        at = valueAt + length;
    }
    while (!syntax.empty() && (syntax.back() == '\0' || syntax.back() == ' ')) syntax.pop_back();
    if (syntax == "1.2.840.10008.1.2.1.99") return Status(Ok{});  // deflated: zlib checks the stream
    if (at + 8 > w.size) {
        if (!complete) return std::nullopt;
        return at == w.size ? Status(Ok{}) : Status::failure("the header is truncated", where);
    }
    if (!syntax.empty()) {
        w.explicitVr = syntax != "1.2.840.10008.1.2";
        w.bigEndian = syntax == "1.2.840.10008.1.2.2";
    } else {
        // No meta header: infer as readers do (PS3.5 has no rule): explicit when a VR follows the tag,
        // big endian when the group number reads smaller that way.
        w.explicitVr = Walker::upper(w.data[at + 4]) && Walker::upper(w.data[at + 5]);
        w.bigEndian = w.data[at] < w.data[at + 1];
    }
    bool sawPixelData = false;
    const uint64_t dataSetAt = at;
    bool ok = w.walkDataSet(at, w.size, false, 0, true, sawPixelData);
    if (!ok && w.explicitVr && w.elements == 0 && !w.fatal && w.error.find("no valid VR") != std::string::npos) {
        // The first element has no VR: GDCM then reads the data set as implicit VR, so its lengths
        // are checked that way (a length beyond the file would make it allocate gigabytes).
        Walker implicit = w;
        implicit.explicitVr = false;
        implicit.error.clear();
        at = dataSetAt;
        ok = implicit.walkDataSet(at, implicit.size, false, 0, true, sawPixelData);
        w = implicit;
    }
    if (ok) return Status(Ok{});
    // Only what would send GDCM into its asserting paths is refused here: a header cut short (the
    // stream at its end) or a byte-swapped item. Other oddities (a VR that is not a VR: mixed
    // explicit/implicit writers) are left to GDCM, which reads some of them.
    const bool truncated = w.error.find("truncated") != std::string::npos;
    if (truncated && !complete) return std::nullopt;
    const bool fatal = w.fatal || truncated || w.error.find("byte-swapped") != std::string::npos || w.error.find("nested more") != std::string::npos;
    return fatal ? Status::failure(w.error, where) : Status(Ok{});
}

}  // namespace

Status checkDicomStructure(const std::filesystem::path& path) {
    const std::string where = path.string();
    std::error_code ec;
    const uint64_t fileSize = std::filesystem::file_size(path, ec);
    if (ec) return Status::failure("cannot read the file size", where);
    std::ifstream in(path, std::ios::binary);
    if (!in) return Status::failure("cannot open the file", where);
    // The header only: read the first 64 KiB, and more (x4) while the walk runs past them, up to
    // 64 MiB; a header longer than that is let through unchecked.
    constexpr uint64_t kFirst = 64u << 10, kMax = 64u << 20;
    std::vector<unsigned char> bytes;
    for (uint64_t want = std::min(fileSize, kFirst);; want = std::min({want * 4, fileSize, kMax})) {
        const std::size_t had = bytes.size();
        bytes.resize(static_cast<std::size_t>(want));
        in.read(reinterpret_cast<char*>(bytes.data() + had), static_cast<std::streamsize>(want - had));
        if (static_cast<uint64_t>(in.gcount()) != want - had) return Status::failure("cannot read the file", where);
        const bool complete = want == fileSize;
        if (auto result = walkHeader(bytes, complete, where)) return *result;
        if (want >= std::min(fileSize, kMax)) return Ok{};
    }
}

}  // namespace isolab::volume::dicom
