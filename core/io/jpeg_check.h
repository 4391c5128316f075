#pragma once
// Damage in a JPEG that OpenCV's decoder hides: a file cut short (no end marker) or with garbage
// in its entropy-coded scan decodes "successfully", the missing part filled with grey, and only
// libjpeg's warnings (which OpenCV drops) tell. Learning or recognising such an image silently
// would store or score a picture nobody took.
#include <cstddef>
#include <string>

namespace heft {

// Whether the bytes begin as a JPEG does (SOI marker).
bool looksLikeJpeg(const unsigned char* bytes, size_t size);

// "" when libjpeg decodes the whole image without a warning; otherwise its first message
// ("Premature end of JPEG file", "Corrupt JPEG data: bad Huffman code", ...). Decodes at 1/8
// scale: every coefficient is still entropy-decoded, so the check sees all the data, at a small
// part of a full decode's cost.
std::string jpegDamage(const unsigned char* bytes, size_t size);

}  // namespace heft
