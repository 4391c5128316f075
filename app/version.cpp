#include "app/version.h"

#include <QtCore/qglobal.h>
#include <opencv2/core/version.hpp>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace heft::app {

std::string versionString() { return std::string(HEFT_VERSION) + " (" + HEFT_GIT_REVISION + ")"; }

std::string versionReport() {
    std::string r = "heft " + versionString() + "\n";
    r += std::string("  Qt      ") + qVersion() + " (built with " + QT_VERSION_STR + ")\n";
    r += std::string("  OpenCV  ") + CV_VERSION + "\n";
    r += "  Eigen   " + std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
         std::to_string(EIGEN_MINOR_VERSION) + "\n";
    return r;
}

}  // namespace heft::app
