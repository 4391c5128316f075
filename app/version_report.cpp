// heft-full only: the report names Qt, VTK and PCL, which only heft-full links (app/heft_full.h).
#include "app/version.h"

#include <QtCore/qglobal.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/core/version.hpp>
#include <libpq-fe.h>
#include <sqlite3.h>
#include <vtkVersion.h>
#include <Eigen/Core>
#ifdef HEFT_HAVE_PCL_HEADERS
#include <pcl/pcl_config.h>
#endif

namespace heft::app {

namespace {

// "6.4.2" or "6.4.2 (built with 6.4.0)" where the library loaded differs from the headers.
std::string runtimeAndBuilt(const std::string& runtime, const std::string& built) {
    return runtime == built ? runtime : runtime + " (built with " + built + ")";
}

}  // namespace

std::string versionReport() {
    std::string r = "heft " + versionString() + "\n";
    r += "  Qt      " + runtimeAndBuilt(qVersion(), QT_VERSION_STR) + "\n";
    r += "  OpenCV  " + runtimeAndBuilt(cv::getVersionString(), CV_VERSION) + "\n";
    r += "  VTK     " + runtimeAndBuilt(vtkVersion::GetVTKVersion(), VTK_VERSION) + "\n";
#ifdef HEFT_HAVE_PCL_HEADERS
    // PCL offers no run-time version query: this is the version of the headers built against.
    r += std::string("  PCL     ") + PCL_VERSION_PRETTY + " (headers)\n";
#else
    r += "  PCL     not found at build time\n";
#endif
    r += "  SQLite  " + runtimeAndBuilt(sqlite3_libversion(), SQLITE_VERSION) + "\n";
    const int pq = PQlibVersion();  // e.g. 150018: 15.18
    r += "  libpq   " + std::to_string(pq / 10000) + "." + std::to_string(pq % 10000) + " (PostgreSQL client)\n";
    r += "  Eigen   " + std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
         std::to_string(EIGEN_MINOR_VERSION) + "\n";
    return r;
}

}  // namespace heft::app
