// PNG through libpng's simplified API (libpng 1.6, png_image): it keeps its setjmp/longjmp error
// handling inside libpng and reports failures in png_image::message, so no C++ frame is ever
// jumped over.
#include "isolab/geom/PngFile.h"

#include <cstring>
#include <limits>
#include <string>

#include <png.h>

#include "isolab/geom/AtomicFile.h"

namespace isolab::geom {
namespace {

constexpr std::size_t kMaxBytes = std::size_t(2) << 30;

png_uint_32 formatOf(int channels) {
    switch (channels) {
    case 1: return PNG_FORMAT_GRAY;
    case 3: return PNG_FORMAT_RGB;
    case 4: return PNG_FORMAT_RGBA;
    default: return std::numeric_limits<png_uint_32>::max();
    }
}

png_image blankImage() {
    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    return image;
}

}  // namespace

Status writePng(const PngImage& image, const std::filesystem::path& path) {
    const std::string where = path.string();
    if (image.width <= 0 || image.height <= 0) return Status::failure("empty image", where);
    const png_uint_32 format = formatOf(image.channels);
    if (format == std::numeric_limits<png_uint_32>::max())
        return Status::failure("a PNG image has 1, 3 or 4 channels, not " + std::to_string(image.channels), where);
    const std::size_t stride = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.channels);
    if (stride > static_cast<std::size_t>(std::numeric_limits<png_int_32>::max()))
        return Status::failure("image too wide for PNG", where);
    if (image.pixels.size() != stride * static_cast<std::size_t>(image.height))
        return Status::failure("image of " + std::to_string(image.width) + "x" + std::to_string(image.height) + "x" +
                                   std::to_string(image.channels) + " has " + std::to_string(image.pixels.size()) + " bytes of pixels",
                               where);
    AtomicFile file(path);
    if (auto ok = file.open(); !ok) return ok;
    png_image png = blankImage();
    png.width = static_cast<png_uint_32>(image.width);
    png.height = static_cast<png_uint_32>(image.height);
    png.format = format;
    const int written = png_image_write_to_stdio(&png, file.stream(), 0, image.pixels.data(), static_cast<png_int_32>(stride), nullptr);
    const std::string message = png.message;
    png_image_free(&png);
    if (!written) return Status::failure("cannot encode the PNG: " + message, where);
    return file.commit();
}

Result<PngImage> readPng(const std::filesystem::path& path, int channels) {
    using R = Result<PngImage>;
    const std::string where = path.string();
    if (channels != 0 && formatOf(channels) == std::numeric_limits<png_uint_32>::max())
        return R::failure("cannot read a PNG as " + std::to_string(channels) + " channels (0, 1, 3 or 4)", where);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return R::failure("no such file", where);
    png_image png = blankImage();
    if (!png_image_begin_read_from_file(&png, path.c_str())) {
        const std::string message = png.message;
        png_image_free(&png);
        return R::failure("not a readable PNG: " + message, where);
    }
    PngImage out;
    if (channels == 0) channels = (png.format & PNG_FORMAT_FLAG_ALPHA) ? 4 : (png.format & PNG_FORMAT_FLAG_COLOR) ? 3 : 1;
    png.format = formatOf(channels);  // 8-bit sRGB samples (no PNG_FORMAT_FLAG_LINEAR)
    out.width = static_cast<int>(png.width);
    out.height = static_cast<int>(png.height);
    out.channels = channels;
    // A damaged header may claim up to 10^6 x 10^6 pixels (libpng's limits).
    const std::size_t bytes = PNG_IMAGE_SIZE(png);
    if (bytes > kMaxBytes) {
        png_image_free(&png);
        return R::failure("a " + std::to_string(out.width) + "x" + std::to_string(out.height) + " PNG is over the 2 GiB this reader takes", where);
    }
    // Zeroed: alpha is removed by compositing onto what the buffer holds (black).
    out.pixels.assign(bytes, 0);
    if (!png_image_finish_read(&png, nullptr, out.pixels.data(), 0, nullptr)) {
        const std::string message = png.message;
        png_image_free(&png);
        return R::failure("damaged PNG: " + message, where);
    }
    return out;
}

}  // namespace isolab::geom
