#include "app/version.h"

#include "heft_git_revision.h"

namespace heft::app {

std::string versionString() { return std::string(HEFT_VERSION) + " (" + HEFT_GIT_REVISION + ")"; }

}  // namespace heft::app
