// A minimal PNG encoder: signature, IHDR (8-bit RGB), one IDAT holding a zlib stream of stored
// deflate blocks (each row prefixed by filter type 0), IEND.
#include "png.h"

#include <algorithm>
#include <array>
#include <vector>

#include "facet/lab/stability.h"

namespace facet::rt {
namespace png {

namespace {

std::array<uint32_t, 256> crcTable() {
    std::array<uint32_t, 256> t{};
    for (uint32_t n = 0; n < 256; ++n) {
        uint32_t c = n;
        for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
        t[n] = c;
    }
    return t;
}

void putBe32(std::string& s, uint32_t v) {
    s.push_back(static_cast<char>(v >> 24));
    s.push_back(static_cast<char>(v >> 16));
    s.push_back(static_cast<char>(v >> 8));
    s.push_back(static_cast<char>(v));
}

void chunk(std::string& out, const char type[4], const std::string& data) {
    putBe32(out, static_cast<uint32_t>(data.size()));
    std::string body(type, 4);
    body += data;
    out += body;
    putBe32(out, crc32(reinterpret_cast<const uint8_t*>(body.data()), body.size()));
}

}  // namespace

uint32_t crc32(const uint8_t* data, size_t size, uint32_t crc) {
    static const std::array<uint32_t, 256> table = crcTable();
    uint32_t c = crc ^ 0xFFFFFFFFu;
    for (size_t i = 0; i < size; ++i) c = table[(c ^ data[i]) & 0xFF] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

uint32_t adler32(const uint8_t* data, size_t size, uint32_t adler) {
    uint32_t a = adler & 0xFFFF, b = adler >> 16;
    for (size_t i = 0; i < size; ++i) {
        a = (a + data[i]) % 65521u;
        b = (b + a) % 65521u;
    }
    return (b << 16) | a;
}

std::string zlibStored(const uint8_t* data, size_t size) {
    std::string z;
    z.push_back(0x78);  // CMF: deflate, 32 KiB window
    z.push_back(0x01);  // FLG: no dictionary, fastest; (0x78 * 256 + 0x01) % 31 == 0
    size_t pos = 0;
    do {
        size_t n = std::min<size_t>(size - pos, 65535);
        bool last = pos + n == size;
        z.push_back(last ? 1 : 0);  // BFINAL, BTYPE = 00 (stored)
        z.push_back(static_cast<char>(n & 0xFF));
        z.push_back(static_cast<char>(n >> 8));
        z.push_back(static_cast<char>(~n & 0xFF));
        z.push_back(static_cast<char>((~n >> 8) & 0xFF));
        z.append(reinterpret_cast<const char*>(data + pos), n);
        pos += n;
    } while (pos < size);
    putBe32(z, adler32(data, size));
    return z;
}

}  // namespace png

std::string encodePng(int width, int height, const std::vector<uint8_t>& rgb) {
    std::string out("\x89PNG\r\n\x1a\n", 8);
    std::string ihdr;
    png::putBe32(ihdr, static_cast<uint32_t>(width));
    png::putBe32(ihdr, static_cast<uint32_t>(height));
    ihdr.push_back(8);  // bit depth
    ihdr.push_back(2);  // colour type: RGB
    ihdr.push_back(0);  // compression: deflate
    ihdr.push_back(0);  // filter method 0
    ihdr.push_back(0);  // no interlace
    png::chunk(out, "IHDR", ihdr);
    std::vector<uint8_t> raw;
    size_t row = static_cast<size_t>(width) * 3;
    raw.reserve((row + 1) * static_cast<size_t>(height));
    for (int y = 0; y < height; ++y) {
        raw.push_back(0);  // filter: none
        size_t at = static_cast<size_t>(y) * row;
        for (size_t i = 0; i < row; ++i) raw.push_back(at + i < rgb.size() ? rgb[at + i] : 0);
    }
    png::chunk(out, "IDAT", png::zlibStored(raw.data(), raw.size()));
    png::chunk(out, "IEND", "");
    return out;
}

}  // namespace facet::rt
