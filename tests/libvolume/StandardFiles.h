#pragma once
// Test-side writers of NIfTI-1, NIfTI-2 and Analyze 7.5 headers byte by byte (nifti1.h, nifti2.h,
// Analyze 7.5 dbh.h offsets), with every header field set by the test, either byte order, and the
// voxels in the file's byte order. Independent of libvolume's reader, so a reader bug cannot hide.
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "TestSupport.h"

namespace isolab::test {

enum class NiftiVersion { Nifti1, Nifti2, Analyze75 };

struct NiftiSpec {
    NiftiVersion version = NiftiVersion::Nifti1;
    bool swapped = false;    ///< write in the other byte order than the host's
    bool pair = false;       ///< .hdr + .img ("ni1"/"ni2"; Analyze is always a pair)
    std::vector<int64_t> dims{4, 5, 6};  ///< dim[1..]; dim[0] = size
    int16_t datatype = 4;    ///< int16
    std::array<double, 8> pixdim{1, 1, 1, 1, 1, 1, 1, 1};
    int qformCode = 0, sformCode = 0;
    std::array<double, 3> quatern{0, 0, 0};
    std::array<double, 3> qoffset{0, 0, 0};
    std::array<std::array<double, 4>, 3> srow{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}};
    double sclSlope = 0, sclInter = 0;
    int64_t voxOffset = -1;  ///< -1: 352 (NIfTI-1), 544 (NIfTI-2), 0 for pairs
};

inline int niftiTypeBytes(int16_t datatype) {
    switch (datatype) {
    case 2: case 256: return 1;
    case 4: case 512: return 2;
    case 8: case 768: case 16: return 4;
    case 64: return 8;
    default: return 1;
    }
}

/// The test's value of voxel (i, j, k) of volume t, representable in every type (0..255 for uint8).
inline double niftiTestValue(int64_t i, int64_t j, int64_t k, int64_t t, int16_t datatype) {
    const double v = double(i + 3 * j + 7 * k + 11 * t);
    return datatype == 256 ? v - 40 : v;  // int8: some negatives
}

class ByteWriter {
public:
    ByteWriter(std::size_t size, bool swapped) : m_bytes(size, '\0'), m_swapped(swapped) {}
    template <class T>
    void put(std::size_t offset, T value) {
        unsigned char b[sizeof(T)];
        std::memcpy(b, &value, sizeof(T));
        if (m_swapped) std::reverse(b, b + sizeof(T));
        std::memcpy(&m_bytes[offset], b, sizeof(T));
    }
    void putText(std::size_t offset, const char* text, std::size_t n) { std::memcpy(&m_bytes[offset], text, n); }
    std::string& bytes() { return m_bytes; }

private:
    std::string m_bytes;
    bool m_swapped;
};

inline std::string niftiHeader(const NiftiSpec& s) {
    const bool v2 = s.version == NiftiVersion::Nifti2;
    const bool pair = s.pair || s.version == NiftiVersion::Analyze75;
    const int64_t voxOffset = s.voxOffset >= 0 ? s.voxOffset : pair ? 0 : (v2 ? 544 : 352);
    const int bytes = niftiTypeBytes(s.datatype);
    ByteWriter w(v2 ? 540 : 348, s.swapped);
    std::array<int64_t, 8> dim{};
    dim[0] = static_cast<int64_t>(s.dims.size());
    for (std::size_t d = 0; d < s.dims.size(); ++d) dim[d + 1] = s.dims[d];
    if (v2) {
        w.put<int32_t>(0, 540);
        w.putText(4, "n+2\0\r\n\032\n", 8);
        if (pair) w.putText(4, "ni2\0\r\n\032\n", 8);
        w.put<int16_t>(12, s.datatype);
        w.put<int16_t>(14, static_cast<int16_t>(8 * bytes));
        for (std::size_t d = 0; d < 8; ++d) w.put<int64_t>(16 + 8 * d, dim[d]);
        for (std::size_t d = 0; d < 8; ++d) w.put<double>(104 + 8 * d, s.pixdim[d]);
        w.put<int64_t>(168, voxOffset);
        w.put<double>(176, s.sclSlope);
        w.put<double>(184, s.sclInter);
        w.put<int32_t>(344, s.qformCode);
        w.put<int32_t>(348, s.sformCode);
        for (std::size_t q = 0; q < 3; ++q) w.put<double>(352 + 8 * q, s.quatern[q]);
        for (std::size_t q = 0; q < 3; ++q) w.put<double>(376 + 8 * q, s.qoffset[q]);
        for (std::size_t r = 0; r < 3; ++r)
            for (std::size_t c = 0; c < 4; ++c) w.put<double>(400 + 32 * r + 8 * c, s.srow[r][c]);
    } else {
        w.put<int32_t>(0, 348);
        for (std::size_t d = 0; d < 8; ++d) w.put<int16_t>(40 + 2 * d, static_cast<int16_t>(dim[d]));
        w.put<int16_t>(70, s.datatype);
        w.put<int16_t>(72, static_cast<int16_t>(8 * bytes));
        for (std::size_t d = 0; d < 8; ++d) w.put<float>(76 + 4 * d, static_cast<float>(s.pixdim[d]));
        w.put<float>(108, static_cast<float>(voxOffset));
        if (s.version == NiftiVersion::Nifti1) {
            w.put<float>(112, static_cast<float>(s.sclSlope));
            w.put<float>(116, static_cast<float>(s.sclInter));
            w.put<int16_t>(252, static_cast<int16_t>(s.qformCode));
            w.put<int16_t>(254, static_cast<int16_t>(s.sformCode));
            for (std::size_t q = 0; q < 3; ++q) w.put<float>(256 + 4 * q, static_cast<float>(s.quatern[q]));
            for (std::size_t q = 0; q < 3; ++q) w.put<float>(268 + 4 * q, static_cast<float>(s.qoffset[q]));
            for (std::size_t r = 0; r < 3; ++r)
                for (std::size_t c = 0; c < 4; ++c) w.put<float>(280 + 16 * r + 4 * c, static_cast<float>(s.srow[r][c]));
            w.putText(344, pair ? "ni1" : "n+1", 4);
        } else {
            w.putText(4, "dsr", 3);  // Analyze: data_type[10] (unused), regular = 'r' at 38
            w.bytes()[38] = 'r';
        }
    }
    return w.bytes();
}

/// The voxels of every volume in the file's byte order, niftiTestValue per voxel.
inline std::string niftiVoxels(const NiftiSpec& s) {
    int64_t n3 = 1, volumes = 1;
    for (std::size_t d = 0; d < s.dims.size(); ++d) (d < 3 ? n3 : volumes) *= s.dims[d];
    const int64_t nx = s.dims[0], ny = s.dims.size() > 1 ? s.dims[1] : 1;
    const int bytes = niftiTypeBytes(s.datatype);
    ByteWriter w(static_cast<std::size_t>(n3 * volumes * bytes), s.swapped);
    for (int64_t t = 0; t < volumes; ++t)
        for (int64_t v = 0; v < n3; ++v) {
            const int64_t i = v % nx, j = (v / nx) % ny, k = v / (nx * ny);
            const double value = niftiTestValue(i, j, k, t, s.datatype);
            const auto at = static_cast<std::size_t>((t * n3 + v) * bytes);
            switch (s.datatype) {
            case 2: w.put<uint8_t>(at, static_cast<uint8_t>(value)); break;
            case 256: w.put<int8_t>(at, static_cast<int8_t>(value)); break;
            case 4: w.put<int16_t>(at, static_cast<int16_t>(value)); break;
            case 512: w.put<uint16_t>(at, static_cast<uint16_t>(value)); break;
            case 8: w.put<int32_t>(at, static_cast<int32_t>(value)); break;
            case 768: w.put<uint32_t>(at, static_cast<uint32_t>(value)); break;
            case 16: w.put<float>(at, static_cast<float>(value)); break;
            case 64: w.put<double>(at, value); break;
            default: break;
            }
        }
    return w.bytes();
}

inline void writeMaybeGz(const std::filesystem::path& path, const std::string& bytes) {
    const std::string name = path.filename().string();
    if (name.size() > 3 && name.compare(name.size() - 3, 3, ".gz") == 0) {
        gzFile f = gzopen(path.c_str(), "wb");
        gzwrite(f, bytes.data(), static_cast<unsigned>(bytes.size()));
        gzclose(f);
    } else {
        writeBytes(path, bytes);
    }
}

/// Writes the file(s): `path` is the .nii(.gz) or, for pairs, the .hdr(.gz) (the .img beside it).
inline void writeNifti(const std::filesystem::path& path, const NiftiSpec& s) {
    const std::string header = niftiHeader(s);
    const std::string voxels = niftiVoxels(s);
    const bool pair = s.pair || s.version == NiftiVersion::Analyze75;
    if (!pair) {
        std::string all = header;
        const int64_t voxOffset = s.voxOffset >= 0 ? s.voxOffset : (s.version == NiftiVersion::Nifti2 ? 544 : 352);
        all.resize(static_cast<std::size_t>(voxOffset), '\0');  // the 4-byte extension flag (0: none)
        writeMaybeGz(path, all + voxels);
        return;
    }
    writeMaybeGz(path, header);
    std::string img = path.filename().string();
    const auto dot = img.find(".hdr");
    img.replace(dot, 4, ".img");
    std::string data(static_cast<std::size_t>(std::max<int64_t>(s.voxOffset, 0)), '\0');
    writeMaybeGz(path.parent_path() / img, data + voxels);
}

}  // namespace isolab::test
