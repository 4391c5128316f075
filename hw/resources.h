#pragma once
// Locates Heft's installed resources (scenes, default parameters, icons): $HEFT_RESOURCES, then
// <prefix>/share/heft next to the executable's bin/, then, only for an executable inside the build
// tree, the source tree it was built from (an installed Heft never reads the build or source tree).
#include <string>
#include <vector>

namespace heft::hw {

// Absolute path of a resource such as "scenes/default.yml". Throws heft::Error when not found.
std::string resourcePath(const std::string& relative);
// The folders searched, in order.
std::vector<std::string> resourceRoots();

}  // namespace heft::hw
