// PNG output: compressed (well under the raw size) and decodable by a second decoder written
// here from the PNG specification (W3C PNG 2nd ed.: chunk layout 5.3, CRC 5.5, filters 9.2),
// with zlib only for the inflate step. It shares no code with libpng's reader.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "facet/lab/stability.h"

namespace {

uint32_t be32(const std::string& s, size_t at) {
    return (uint32_t(uint8_t(s[at])) << 24) | (uint32_t(uint8_t(s[at + 1])) << 16) |
           (uint32_t(uint8_t(s[at + 2])) << 8) | uint32_t(uint8_t(s[at + 3]));
}

// Decodes an 8-bit RGB, non-interlaced PNG; false (with *why) on anything else or any damage.
bool decodeRgbPng(const std::string& png, int* w, int* h, std::vector<uint8_t>* rgb,
                  std::string* why) {
    if (png.compare(0, 8, std::string("\x89PNG\r\n\x1a\n", 8)) != 0)
        return *why = "signature", false;
    std::string idat;
    bool ended = false;
    for (size_t at = 8; at + 12 <= png.size() && !ended;) {
        const uint32_t len = be32(png, at);
        const std::string type = png.substr(at + 4, 4);
        if (at + 12 + len > png.size()) return *why = "truncated chunk " + type, false;
        const uLong crc = crc32(0, reinterpret_cast<const Bytef*>(png.data() + at + 4), len + 4);
        if (crc != be32(png, at + 8 + len)) return *why = "bad CRC in " + type, false;
        const std::string data = png.substr(at + 8, len);
        if (type == "IHDR") {
            *w = int(be32(data, 0));
            *h = int(be32(data, 4));
            if (data[8] != 8 || data[9] != 2 || data[12] != 0) return *why = "not 8-bit RGB", false;
        } else if (type == "IDAT") {
            idat += data;
        } else if (type == "IEND") {
            ended = true;
        }
        at += 12 + len;
    }
    if (!ended) return *why = "no IEND", false;
    const size_t row = size_t(*w) * 3;
    std::vector<uint8_t> raw((row + 1) * size_t(*h));
    uLongf n = raw.size();
    if (uncompress(raw.data(), &n, reinterpret_cast<const Bytef*>(idat.data()), idat.size()) !=
            Z_OK ||
        n != raw.size())
        return *why = "zlib stream", false;
    rgb->assign(row * size_t(*h), 0);
    for (int y = 0; y < *h; ++y) {
        const uint8_t f = raw[size_t(y) * (row + 1)];
        const uint8_t* in = &raw[size_t(y) * (row + 1) + 1];
        uint8_t* out = &(*rgb)[size_t(y) * row];
        const uint8_t* up = y ? out - row : nullptr;
        for (size_t i = 0; i < row; ++i) {
            const int a = i >= 3 ? out[i - 3] : 0, b = up ? up[i] : 0,
                      c = (up && i >= 3) ? up[i - 3] : 0;
            int pred = 0;
            if (f == 1) pred = a;
            if (f == 2) pred = b;
            if (f == 3) pred = (a + b) / 2;
            if (f == 4) {  // Paeth (9.4)
                const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b),
                          pc = std::abs(p - c);
                pred = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
            }
            if (f > 4) return *why = "filter type " + std::to_string(f), false;
            out[i] = uint8_t(in[i] + pred);
        }
    }
    return true;
}

// A picture like a heat map: a smooth colour ramp with one row of NaN magenta.
std::vector<uint8_t> heatMapLike(int w, int h) {
    std::vector<uint8_t> rgb(size_t(w) * size_t(h) * 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            uint8_t* p = &rgb[(size_t(y) * size_t(w) + size_t(x)) * 3];
            const bool nan_row = y == h / 3;
            p[0] = nan_row ? 255 : uint8_t(x * 255 / (w - 1));
            p[1] = nan_row ? 0 : uint8_t((x + y) * 255 / (w + h - 2));
            p[2] = nan_row ? 255 : uint8_t(y * 255 / (h - 1));
        }
    return rgb;
}

TEST(Png, CompressedAndDecodedByASecondDecoder) {
    const int w = 256, h = 192;
    const std::vector<uint8_t> rgb = heatMapLike(w, h);
    const std::string png = facet::rt::encodePng(w, h, rgb);
    // Raw: 256 * 192 * 3 = 147456 bytes (the old encoder's stored blocks were slightly more).
    EXPECT_LT(png.size(), rgb.size() / 4) << "a smooth heat map should compress well";
    int dw = 0, dh = 0;
    std::vector<uint8_t> back;
    std::string why;
    ASSERT_TRUE(decodeRgbPng(png, &dw, &dh, &back, &why)) << why;
    EXPECT_EQ(dw, w);
    EXPECT_EQ(dh, h);
    EXPECT_TRUE(back == rgb) << "the decoded pixels differ from the encoded ones";
}

TEST(Png, TheDecoderRejectsDamage) {
    const std::string png = facet::rt::encodePng(16, 16, heatMapLike(16, 16));
    std::string bad = png;
    bad[40] = char(bad[40] ^ 0x55);  // inside IDAT (after the 33-byte signature + IHDR)
    int w, h;
    std::vector<uint8_t> rgb;
    std::string why;
    EXPECT_FALSE(decodeRgbPng(bad, &w, &h, &rgb, &why));
    EXPECT_THROW(facet::rt::encodePng(4, 4, std::vector<uint8_t>(5)), std::invalid_argument);
}

}  // namespace
