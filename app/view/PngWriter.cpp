#include "PngWriter.h"

#include <cstring>

#include <zlib.h>

#include "isolab/geom/AtomicFile.h"

namespace isolab::view {
namespace {

void putU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

// A chunk is length, type, data, and the CRC-32 of type and data (PNG spec 5.3).
void putChunk(std::vector<std::uint8_t>& out, const char* type, const std::vector<std::uint8_t>& data) {
    putU32(out, static_cast<std::uint32_t>(data.size()));
    const std::size_t typeAt = out.size();
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), data.begin(), data.end());
    const uLong crc = crc32(0L, out.data() + typeAt, static_cast<uInt>(4 + data.size()));
    putU32(out, static_cast<std::uint32_t>(crc));
}

}  // namespace

std::vector<std::uint8_t> encodePng(const RgbImage& image) {
    ISOLAB_CHECK(image.width > 0 && image.height > 0);
    ISOLAB_CHECK(image.pixels.size() == static_cast<std::size_t>(image.width) * image.height * 3);
    const std::size_t stride = static_cast<std::size_t>(image.width) * 3;
    std::vector<std::uint8_t> raw;
    raw.reserve((stride + 1) * image.height);
    for (int y = 0; y < image.height; ++y) {
        raw.push_back(0);  // filter type 0 (None)
        const auto* row = image.pixels.data() + stride * y;
        raw.insert(raw.end(), row, row + stride);
    }
    uLongf compressedSize = compressBound(static_cast<uLong>(raw.size()));
    std::vector<std::uint8_t> idat(compressedSize);
    const int rc = compress2(idat.data(), &compressedSize, raw.data(), static_cast<uLong>(raw.size()), 6);
    ISOLAB_CHECK(rc == Z_OK);
    idat.resize(compressedSize);

    std::vector<std::uint8_t> ihdr;
    putU32(ihdr, static_cast<std::uint32_t>(image.width));
    putU32(ihdr, static_cast<std::uint32_t>(image.height));
    ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // bit depth 8, colour type 2 (RGB), deflate, filter 0, no interlace

    std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    putChunk(png, "IHDR", ihdr);
    putChunk(png, "IDAT", idat);
    putChunk(png, "IEND", {});
    return png;
}

Status writePng(const RgbImage& image, const std::filesystem::path& path) {
    const std::vector<std::uint8_t> png = encodePng(image);
    AtomicFile file(path);
    if (auto opened = file.open(); !opened) return opened;
    file.write(png.data(), png.size());
    return file.commit();
}

}  // namespace isolab::view
