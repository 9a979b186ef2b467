// A minimal PNG encoder (8-bit RGB, zlib with stored deflate blocks): no library.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace facet::rt::png {

/// CRC-32 (ISO 3309, polynomial 0xEDB88320 reflected), as PNG chunks use it.
uint32_t crc32(const uint8_t* data, size_t size, uint32_t crc = 0);
/// Adler-32 (RFC 1950), the zlib stream's checksum.
uint32_t adler32(const uint8_t* data, size_t size, uint32_t adler = 1);
/// A zlib stream (RFC 1950) holding `data` in stored (uncompressed) deflate blocks (RFC 1951).
std::string zlibStored(const uint8_t* data, size_t size);

}  // namespace facet::rt::png
