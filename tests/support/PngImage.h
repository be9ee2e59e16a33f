#pragma once
// A small PNG decoder for tests and test tools (no Catch): 8-bit greyscale, grey+alpha, RGB and
// RGBA, not interlaced, every scanline filter (PNG spec 9.2), IDAT inflated with zlib. Enough for
// whatever PNG writer Isolab uses, whichever filters it picks. Link ZLIB::ZLIB.
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace isolab::test {

/// Decoded pixels, RGBA 8-bit, rows top to bottom (alpha 255 where the file has none).
struct PngImage {
    int width = 0, height = 0;
    int channels = 0;  ///< as stored: 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA
    std::vector<std::uint8_t> rgba;
    const std::uint8_t* at(int x, int y) const { return &rgba[(static_cast<std::size_t>(y) * width + x) * 4]; }
};

namespace detail {
inline std::uint32_t pngBe32(const std::vector<unsigned char>& b, std::size_t at) {
    return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) | (std::uint32_t{b[at + 2]} << 8) | b[at + 3];
}
inline int paeth(int a, int b, int c) {
    const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
    return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}
}  // namespace detail

/// Decodes @p path into @p image; on failure returns false and says why in @p error.
inline bool readPngImage(const std::filesystem::path& path, PngImage& image, std::string& error) {
    const auto fail = [&](const std::string& why) {
        error = path.string() + ": " + why;
        return false;
    };
    std::ifstream in(path, std::ios::binary);
    if (!in) return fail("cannot open");
    const std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), {});
    static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (b.size() < 8 + 25 || !std::equal(kSignature, kSignature + 8, b.begin())) return fail("not a PNG");
    std::vector<unsigned char> idat;
    int depth = 0, colourType = -1, interlace = 0;
    for (std::size_t at = 8; at + 12 <= b.size();) {
        const std::uint32_t length = detail::pngBe32(b, at);
        if (at + 12 + length > b.size()) return fail("truncated chunk");
        const std::string type(b.begin() + static_cast<std::ptrdiff_t>(at + 4), b.begin() + static_cast<std::ptrdiff_t>(at + 8));
        const std::size_t data = at + 8;
        if (type == "IHDR") {
            image.width = static_cast<int>(detail::pngBe32(b, data));
            image.height = static_cast<int>(detail::pngBe32(b, data + 4));
            depth = b[data + 8];
            colourType = b[data + 9];
            interlace = b[data + 12];
        } else if (type == "IDAT") {
            idat.insert(idat.end(), b.begin() + static_cast<std::ptrdiff_t>(data), b.begin() + static_cast<std::ptrdiff_t>(data + length));
        } else if (type == "IEND") {
            break;
        }
        at += 12 + length;
    }
    static const int kChannels[7] = {1, 0, 3, 0, 2, 0, 4};
    if (depth != 8 || colourType < 0 || colourType > 6 || kChannels[colourType] == 0 || interlace != 0)
        return fail("only 8-bit, non-interlaced grey/RGB(A) PNGs are read here");
    if (image.width <= 0 || image.height <= 0 || image.width > 1 << 16 || image.height > 1 << 16)
        return fail("bad size");
    image.channels = kChannels[colourType];
    const std::size_t stride = static_cast<std::size_t>(image.width) * image.channels;
    std::vector<unsigned char> raw((stride + 1) * static_cast<std::size_t>(image.height));
    uLongf size = raw.size();
    if (uncompress(raw.data(), &size, idat.data(), static_cast<uLong>(idat.size())) != Z_OK || size != raw.size())
        return fail("image data does not inflate to its size");
    std::vector<unsigned char> previous(stride, 0), row(stride);
    const std::size_t bpp = static_cast<std::size_t>(image.channels);
    image.rgba.assign(static_cast<std::size_t>(image.width) * image.height * 4, 255);
    for (int y = 0; y < image.height; ++y) {
        const unsigned char* line = &raw[static_cast<std::size_t>(y) * (stride + 1)];
        const int filter = line[0];
        if (filter > 4) return fail("bad scanline filter " + std::to_string(filter));
        for (std::size_t i = 0; i < stride; ++i) {
            const int a = i >= bpp ? row[i - bpp] : 0, up = previous[i], c = i >= bpp ? previous[i - bpp] : 0;
            const int predictor = filter == 1 ? a : filter == 2 ? up : filter == 3 ? (a + up) / 2 : filter == 4 ? detail::paeth(a, up, c) : 0;
            row[i] = static_cast<unsigned char>(line[1 + i] + predictor);
        }
        for (int x = 0; x < image.width; ++x) {
            const unsigned char* p = &row[static_cast<std::size_t>(x) * bpp];
            std::uint8_t* q = &image.rgba[(static_cast<std::size_t>(y) * image.width + x) * 4];
            if (image.channels <= 2) q[0] = q[1] = q[2] = p[0];
            else q[0] = p[0], q[1] = p[1], q[2] = p[2];
            if (image.channels == 2) q[3] = p[1];
            if (image.channels == 4) q[3] = p[3];
        }
        previous.swap(row);
    }
    return true;
}

}  // namespace isolab::test
