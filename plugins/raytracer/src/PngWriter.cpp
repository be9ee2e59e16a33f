// PNG (RFC 2083): signature, IHDR, one zlib IDAT of filter-0 scanlines, IEND; each chunk CRC-32.
#include "PngWriter.h"

#include <zlib.h>

#include "isolab/geom/AtomicFile.h"

namespace isolab::raytracer {

namespace {

void putBigEndian(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

void appendChunk(std::vector<std::uint8_t>& png, const char* type, const std::vector<std::uint8_t>& data) {
    putBigEndian(png, static_cast<std::uint32_t>(data.size()));
    const std::size_t start = png.size();
    png.insert(png.end(), type, type + 4);
    png.insert(png.end(), data.begin(), data.end());
    const uLong crc = crc32(0L, png.data() + start, static_cast<uInt>(png.size() - start));
    putBigEndian(png, static_cast<std::uint32_t>(crc));
}

}  // namespace

Status writeRgbPng(const std::vector<std::uint8_t>& rgb, int width, int height, const std::filesystem::path& path) {
    if (width <= 0 || height <= 0 || rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3)
        return Status::failure("image size does not match its pixels", path.string());
    const std::size_t row = static_cast<std::size_t>(width) * 3;
    std::vector<std::uint8_t> raw;
    raw.reserve((row + 1) * static_cast<std::size_t>(height));
    for (int y = 0; y < height; ++y) {
        raw.push_back(0);  // filter type None
        raw.insert(raw.end(), rgb.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y)),
                   rgb.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y + 1)));
    }
    uLongf packedSize = compressBound(static_cast<uLong>(raw.size()));
    std::vector<std::uint8_t> packed(packedSize);
    if (compress2(packed.data(), &packedSize, raw.data(), static_cast<uLong>(raw.size()), 6) != Z_OK)
        return Status::failure("PNG compression failed", path.string());
    packed.resize(packedSize);
    std::vector<std::uint8_t> png{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    std::vector<std::uint8_t> header;
    putBigEndian(header, static_cast<std::uint32_t>(width));
    putBigEndian(header, static_cast<std::uint32_t>(height));
    header.insert(header.end(), {8, 2, 0, 0, 0});  // 8-bit, colour type 2 (RGB), deflate, filter 0, no interlace
    appendChunk(png, "IHDR", header);
    appendChunk(png, "IDAT", packed);
    appendChunk(png, "IEND", {});
    AtomicFile file(path);
    if (auto ok = file.open(); !ok) return ok;
    if (!file.write(png.data(), png.size())) return Status::failure("write failed", path.string());
    return file.commit();
}

Status writeImagePng(const Image& image, const std::filesystem::path& path) {
    std::vector<std::uint8_t> rgb;
    rgb.reserve(image.pixels.size() * 3);
    for (const Rgb& p : image.pixels) {
        rgb.push_back(linearToSrgb8(p.r));
        rgb.push_back(linearToSrgb8(p.g));
        rgb.push_back(linearToSrgb8(p.b));
    }
    return writeRgbPng(rgb, image.width, image.height, path);
}

}  // namespace isolab::raytracer
