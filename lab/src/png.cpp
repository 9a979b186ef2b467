// PNG files through libpng (its simplified write API): 8-bit RGB, zlib-compressed, adaptive
// row filters chosen by libpng.
#include <png.h>

#include <stdexcept>
#include <vector>

#include "facet/lab/stability.h"

namespace facet::rt {

std::string encodePng(int width, int height, const std::vector<uint8_t>& rgb) {
    if (width <= 0 || height <= 0 ||
        rgb.size() != static_cast<size_t>(width) * static_cast<size_t>(height) * 3)
        throw std::invalid_argument("encodePng: the pixels are not width * height * 3 bytes");
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = static_cast<png_uint_32>(width);
    image.height = static_cast<png_uint_32>(height);
    image.format = PNG_FORMAT_RGB;
    png_alloc_size_t size = 0;
    // The first call measures, the second writes.
    if (!png_image_write_to_memory(&image, nullptr, &size, 0, rgb.data(), 0, nullptr))
        throw std::runtime_error(std::string("libpng: ") + image.message);
    std::string out(size, '\0');
    if (!png_image_write_to_memory(&image, out.data(), &size, 0, rgb.data(), 0, nullptr))
        throw std::runtime_error(std::string("libpng: ") + image.message);
    out.resize(size);
    return out;
}

}  // namespace facet::rt
