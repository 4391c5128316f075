#include "core/calib/hand_eye_file.h"

#include "core/db/records.h"
#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/yaml_file.h"

#include <opencv2/core/eigen.hpp>

#include <cmath>
#include <cstdio>

namespace heft {

namespace {

cv::Mat matOf(const Eigen::Isometry3d& T) {
    cv::Mat m;
    Eigen::Matrix4d M = T.matrix();
    cv::eigen2cv(M, m);
    return m;
}

Eigen::Isometry3d transformFrom(const cv::FileStorage& fs, const char* key, const std::string& path) {
    cv::Mat m;
    fs[key] >> m;
    if (m.rows != 4 || m.cols != 4) throw Error(path + ": " + key + " must be a 4x4 matrix");
    m.convertTo(m, CV_64F);
    Eigen::Matrix4d M;
    cv::cv2eigen(m, M);
    if (!M.allFinite()) throw Error(path + ": " + key + " holds a value that is not finite");
    Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-4 || R.determinant() < 0 ||
        (M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
        throw Error(path + ": " + key + " is not a rigid transform (a rotation and a translation, last row 0 0 0 1)");
    if (M.topRightCorner<3, 1>().norm() > 100) throw Error(path + ": " + key + " puts the camera over 100 m from the arm");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R;
    T.translation() = M.topRightCorner<3, 1>();
    return T;
}

double number(const cv::FileStorage& fs, const char* key, const std::string& path) {
    cv::FileNode n = fs[key];
    if (n.empty() || (!n.isReal() && !n.isInt())) throw Error(path + ": " + key + " is missing or not a number");
    double v = double(n);
    if (!std::isfinite(v)) throw Error(path + ": " + key + " is not finite");
    return v;
}

}  // namespace

HandEyeFile handEyeFileFor(const HandEyeResult& r, const StereoCalibration& calib, const std::string& arm,
                           const std::string& camera) {
    HandEyeFile f;
    f.baseFromCamera = r.baseFromCamera, f.gripperFromBoard = r.gripperFromBoard;
    f.method = r.method, f.created = db::nowIso8601(), f.arm = arm, f.camera = camera;
    f.imageSize = calib.imageSize();
    f.fx = calib.fx(), f.fy = calib.fy(), f.cxLeft = calib.cxLeft(), f.cxRight = calib.cxRight(), f.cy = calib.cy();
    f.baseline_m = calib.baseline_m();
    f.posesUsed = r.posesUsed, f.posesSkipped = r.posesSkipped;
    f.residual_mm = r.residual_mm, f.residual_deg = r.residual_deg;
    f.poses = r.poses;
    return f;
}

void saveHandEye(const HandEyeFile& f, const std::string& path) {
    cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    fs << "base_from_camera" << matOf(f.baseFromCamera);
    fs << "gripper_from_board" << matOf(f.gripperFromBoard);
    fs << "method" << f.method << "created" << f.created << "arm" << f.arm << "camera" << f.camera;
    fs << "image_width" << f.imageSize.width << "image_height" << f.imageSize.height;
    fs << "fx" << f.fx << "fy" << f.fy << "cx_left" << f.cxLeft << "cx_right" << f.cxRight << "cy" << f.cy
       << "baseline_m" << f.baseline_m;
    fs << "poses_used" << f.posesUsed << "poses_skipped" << f.posesSkipped;
    fs << "residual_mm" << f.residual_mm << "residual_deg" << f.residual_deg;
    fs << "poses" << "[";
    for (const auto& p : f.poses) {
        fs << "{" << "name" << p.name << "used" << int(p.used);
        if (p.used) fs << "residual_mm" << p.position_mm << "residual_deg" << p.rotation_deg << "right_error_px" << p.rightError_px;
        else fs << "skipped" << p.skipped;
        fs << "}";
    }
    fs << "]";
    writeFileAtomically(path, fs.releaseAndGetString());
}

HandEyeFile loadHandEye(const std::string& path) {
    cv::FileStorage fs = openYamlFile(path, "hand-eye file");
    HandEyeFile f;
    f.path = path;
    f.baseFromCamera = transformFrom(fs, "base_from_camera", path);
    if (!fs["gripper_from_board"].empty()) f.gripperFromBoard = transformFrom(fs, "gripper_from_board", path);
    fs["method"] >> f.method;
    fs["created"] >> f.created;
    fs["arm"] >> f.arm;
    fs["camera"] >> f.camera;
    f.imageSize = cv::Size(int(number(fs, "image_width", path)), int(number(fs, "image_height", path)));
    f.fx = number(fs, "fx", path), f.fy = number(fs, "fy", path);
    f.cxLeft = number(fs, "cx_left", path), f.cxRight = number(fs, "cx_right", path), f.cy = number(fs, "cy", path);
    f.baseline_m = number(fs, "baseline_m", path);
    if (!fs["residual_mm"].empty()) f.residual_mm = number(fs, "residual_mm", path);
    if (!fs["residual_deg"].empty()) f.residual_deg = number(fs, "residual_deg", path);
    if (!fs["poses_used"].empty()) f.posesUsed = int(number(fs, "poses_used", path));
    if (!fs["poses_skipped"].empty()) f.posesSkipped = int(number(fs, "poses_skipped", path));
    return f;
}

std::string handEyeCameraMismatch(const HandEyeFile& f, const StereoCalibration& c) {
    auto differs = [](double a, double b, double tol) { return std::abs(a - b) > tol; };
    char buf[512];
    if (f.imageSize != c.imageSize()) {
        std::snprintf(buf, sizeof buf, "%s was made for %dx%d images, the camera's calibration %s is for %dx%d",
                      f.path.c_str(), f.imageSize.width, f.imageSize.height, c.origin().c_str(), c.imageSize().width,
                      c.imageSize().height);
        return buf;
    }
    // Half a pixel of focal length or principal point, a tenth of a millimetre of baseline: a
    // recalibration of the same rig agrees to that, another camera does not.
    if (differs(f.fx, c.fx(), 0.5) || differs(f.fy, c.fy(), 0.5) || differs(f.cxLeft, c.cxLeft(), 0.5) ||
        differs(f.cxRight, c.cxRight(), 0.5) || differs(f.cy, c.cy(), 0.5) || differs(f.baseline_m, c.baseline_m(), 1e-4)) {
        std::snprintf(buf, sizeof buf,
                      "%s was made for another camera (fx %.1f px, cx %.1f/%.1f px, cy %.1f px, baseline %.4f m); the "
                      "calibration %s has fx %.1f px, cx %.1f/%.1f px, cy %.1f px, baseline %.4f m: calibrate the hand-eye "
                      "again with this camera (heft calibrate-hand-eye)",
                      f.path.c_str(), f.fx, f.cxLeft, f.cxRight, f.cy, f.baseline_m, c.origin().c_str(), c.fx(),
                      c.cxLeft(), c.cxRight(), c.cy(), c.baseline_m());
        return buf;
    }
    return {};
}

}  // namespace heft
