#pragma once
// YAML files read with OpenCV's FileStorage (calibrations, recordings' meta.yml, scenes, image
// lists). OpenCV 4.6's YAML parser asserts on some malformed files and loops forever on others
// (tests/fuzz/regressions/recording/opencv-yaml-hang.txt), so Heft checks the text's structure
// itself first: indentation that nests consistently, no tabs, brackets and quotes closed. Files
// in OpenCV's XML or JSON forms are passed through unchecked.
#include <opencv2/core.hpp>

#include <string>
#include <string_view>

namespace heft {

// Throws heft::Error starting with `path` and saying which line is wrong.
void checkYamlStructure(std::string_view text, const std::string& path);

// Reads `path` (a regular file of at most 16 MiB), checks it, and parses it. `what` names the
// kind of file for messages ("calibration file", "meta.yml"). Throws heft::Error naming the path.
cv::FileStorage openYamlFile(const std::string& path, const std::string& what);

}  // namespace heft
