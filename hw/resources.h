#pragma once
// Locates Heft's installed resources (scenes, default parameters, icons): $HEFT_RESOURCES, then
// <prefix>/share/heft next to the executable's bin/, then the source tree it was built from.
#include <string>

namespace heft::hw {

// Absolute path of a resource such as "scenes/default.yml". Throws heft::Error when not found.
std::string resourcePath(const std::string& relative);

}  // namespace heft::hw
