#pragma once
// Image files read with OpenCV's decoders. cv::imread returns an empty image for a missing or
// undecodable file, but throws an assertion with no file name for some malformed headers (a PFM
// with a negative width): this wrapper turns those into heft::Error naming the file, and refuses
// what is not a regular file (a FIFO would block the reader).
#include <opencv2/core/mat.hpp>

#include <string>

namespace heft {

// As cv::imread (empty when missing or not an image); throws heft::Error naming `path` when the
// decoder itself fails or the path is not a regular file.
cv::Mat readImageFile(const std::string& path, int flags);

}  // namespace heft
