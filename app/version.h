#pragma once
#include <string>

namespace heft::app {

std::string versionString();  // "0.1.0 (abc1234)"
std::string versionReport();  // the version, the revision and the libraries it runs with

}  // namespace heft::app
