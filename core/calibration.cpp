#include "core/calibration.h"

#include "core/error.h"
#include "core/io/yaml_file.h"
#include "core/io/atomic_file.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace heft {

namespace {

cv::Mat asDouble(const cv::Mat& m) {
    cv::Mat d;
    m.convertTo(d, CV_64F);
    return d;
}

bool nearlyIdentity(const cv::Mat& R) { return cv::norm(R, cv::Mat::eye(3, 3, CV_64F), cv::NORM_INF) < 1e-9; }

void checkShape(const cv::Mat& m, int rows, int cols, const std::string& name, const std::string& path) {
    if (m.empty()) throw Error(path + ": calibration entry " + name + " is missing");
    if (!(m.rows == rows && m.cols == cols) && !(m.total() == size_t(rows * cols) && cols == 1))
        throw Error(path + ": calibration entry " + name + " has shape " + std::to_string(m.rows) + "x" +
                    std::to_string(m.cols) + ", expected " + std::to_string(rows) + "x" + std::to_string(cols));
}

cv::Mat readMat(const cv::FileStorage& fs, const char* name) {
    cv::Mat m;
    if (!fs[name].empty()) fs[name] >> m;
    return m;
}

// Middlebury 2014 calib.txt: cam0=[f 0 cx; 0 f cy; 0 0 1], cam1=..., doffs, baseline (mm), width, height.
StereoCalibration loadMiddlebury(const std::string& path) {
    std::ifstream in(path);
    std::map<std::string, std::string> kv;
    std::string line;
    while (std::getline(in, line)) {
        auto eq = line.find('=');
        if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
    }
    auto matrix = [&](const char* key) {
        if (!kv.count(key)) throw Error(path + ": Middlebury calibration lacks '" + key + "'");
        std::string s = kv[key];
        for (char& c : s)
            if (c == '[' || c == ']' || c == ';') c = ' ';
        std::istringstream ss(s);
        std::vector<double> v;
        double x;
        while (ss >> x) v.push_back(x);
        if (v.size() != 9) throw Error(path + ": '" + key + "' is not a 3x3 matrix");
        return v;
    };
    auto number = [&](const char* key) {
        if (!kv.count(key)) throw Error(path + ": Middlebury calibration lacks '" + key + "'");
        size_t used = 0;
        double v = 0;
        try {
            v = std::stod(kv[key], &used);
        } catch (const std::exception&) {
            used = 0;
        }
        while (used < kv[key].size() && std::isspace(static_cast<unsigned char>(kv[key][used]))) ++used;
        if (used == 0 || used != kv[key].size() || !std::isfinite(v))
            throw Error(path + ": '" + key + "' is not a finite number: " + kv[key]);
        return v;
    };
    auto c0 = matrix("cam0"), c1 = matrix("cam1");
    double baseline_mm = number("baseline");
    int w = int(number("width")), h = int(number("height"));
    if (baseline_mm <= 0 || w <= 0 || h <= 0 || c0[0] <= 0)
        throw Error(path + ": baseline, focal length and image size must be positive");
    auto calib = StereoCalibration::rectified(cv::Size(w, h), c0[0], c0[4], c0[2], c0[5], baseline_mm / 1000.0);
    // The right principal point differs by doffs; keep it, so disparity d relates to depth by
    // Z = f B / (d + doffs), exactly as Middlebury defines it.
    cv::Mat M1 = (cv::Mat_<double>(3, 3) << c0[0], 0, c0[2], 0, c0[4], c0[5], 0, 0, 1);
    cv::Mat M2 = (cv::Mat_<double>(3, 3) << c1[0], 0, c1[2], 0, c1[4], c1[5], 0, 0, 1);
    cv::Mat T = (cv::Mat_<double>(3, 1) << -baseline_mm / 1000.0, 0, 0);
    return StereoCalibration::fromRaw(cv::Size(w, h), M1, cv::Mat::zeros(1, 5, CV_64F), M2,
                                      cv::Mat::zeros(1, 5, CV_64F), cv::Mat::eye(3, 3, CV_64F), T,
                                      "middlebury:" + path);
}

cv::Mat readEurocMatrix(const cv::FileNode& node, int rows, int cols, const std::string& what, const std::string& path) {
    std::vector<double> data;
    node["data"] >> data;
    if (data.size() != size_t(rows * cols)) throw Error(path + ": " + what + " must have " + std::to_string(rows * cols) + " values");
    return cv::Mat(data, true).reshape(1, rows);
}

// EuRoC/ASL: mav0/cam0/sensor.yaml and mav0/cam1/sensor.yaml (pinhole, radial-tangential).
StereoCalibration loadEuroc(const std::string& path) {
    fs::path p(path);
    fs::path cam0 = fs::is_directory(p) ? p / "cam0" / "sensor.yaml" : p;
    fs::path cam1 = cam0.parent_path().parent_path() / "cam1" / "sensor.yaml";
    struct Cam { cv::Mat K, D, T_BS; cv::Size size; };
    auto read = [](const fs::path& file) {
        cv::FileStorage f = openYamlFile(file.string(), "EuRoC sensor.yaml");
        Cam c;
        std::vector<double> in, dist;
        std::vector<int> res;
        f["intrinsics"] >> in;
        f["distortion_coefficients"] >> dist;
        f["resolution"] >> res;
        if (in.size() != 4 || dist.size() != 4 || res.size() != 2)
            throw Error(file.string() + ": needs intrinsics [fu fv cu cv], 4 distortion_coefficients and resolution");
        c.K = (cv::Mat_<double>(3, 3) << in[0], 0, in[2], 0, in[1], in[3], 0, 0, 1);
        c.D = cv::Mat(dist, true).reshape(1, 1);
        c.size = cv::Size(res[0], res[1]);
        c.T_BS = readEurocMatrix(f["T_BS"], 4, 4, "T_BS", file.string());
        return c;
    };
    if (!fs::exists(cam0)) throw Error(cam0.string() + ": no such EuRoC sensor.yaml");
    if (!fs::exists(cam1)) throw Error(cam1.string() + ": the right camera's sensor.yaml is missing");
    Cam c0 = read(cam0), c1 = read(cam1);
    // OpenCV wants the left-to-right transform: X1 = R X0 + T, i.e. inv(T_BS1) * T_BS0.
    cv::Mat T10 = c1.T_BS.inv() * c0.T_BS;
    cv::Mat R = T10(cv::Rect(0, 0, 3, 3)).clone(), T = T10(cv::Rect(3, 0, 1, 3)).clone();
    return StereoCalibration::fromRaw(c0.size, c0.K, c0.D, c1.K, c1.D, R, T, "euroc:" + cam0.parent_path().parent_path().string());
}

StereoCalibration loadOpenCv(const std::string& path, cv::Size sizeHint) {
    auto open = [](const std::string& file) {
        return openYamlFile(file, "calibration file");
    };
    cv::FileStorage f = open(path);
    cv::Mat M1 = readMat(f, "M1"), D1 = readMat(f, "D1"), M2 = readMat(f, "M2"), D2 = readMat(f, "D2");
    cv::Mat R = readMat(f, "R"), T = readMat(f, "T");
    cv::Size size = sizeHint;
    int w = 0, h = 0;
    if (!f["image_width"].empty()) f["image_width"] >> w;
    if (!f["image_height"].empty()) f["image_height"] >> h;
    if (w > 0 && h > 0) size = cv::Size(w, h);
    // OpenCV's stereo_calib sample splits the model into intrinsics.yml and extrinsics.yml.
    fs::path dir = fs::path(path).parent_path();
    if (M1.empty() && fs::exists(dir / "intrinsics.yml")) {
        cv::FileStorage fi = open((dir / "intrinsics.yml").string());
        M1 = readMat(fi, "M1"), D1 = readMat(fi, "D1"), M2 = readMat(fi, "M2"), D2 = readMat(fi, "D2");
    }
    if (R.empty() && fs::exists(dir / "extrinsics.yml")) {
        cv::FileStorage fe = open((dir / "extrinsics.yml").string());
        R = readMat(fe, "R"), T = readMat(fe, "T");
    }
    checkShape(M1, 3, 3, "M1", path);
    checkShape(M2, 3, 3, "M2", path);
    checkShape(R, 3, 3, "R", path);
    checkShape(T, 3, 1, "T", path);
    if (D1.empty()) D1 = cv::Mat::zeros(1, 5, CV_64F);
    if (D2.empty()) D2 = cv::Mat::zeros(1, 5, CV_64F);
    if (size.width <= 0 || size.height <= 0)
        throw Error(path + ": the calibration does not state the image size (image_width, image_height)");
    return StereoCalibration::fromRaw(size, M1, D1, M2, D2, R, T.reshape(1, 3), "opencv:" + path);
}

}  // namespace

StereoCalibration StereoCalibration::rectified(cv::Size size, double fx, double fy, double cx, double cy,
                                               double baseline_m) {
    StereoCalibration c;
    c.size_ = size;
    c.fx_ = fx, c.fy_ = fy, c.cxLeft_ = cx, c.cxRight_ = cx, c.cy_ = cy, c.baseline_ = baseline_m;
    c.M1_ = (cv::Mat_<double>(3, 3) << fx, 0, cx, 0, fy, cy, 0, 0, 1);
    c.M2_ = c.M1_.clone();
    c.D1_ = cv::Mat::zeros(1, 5, CV_64F);
    c.D2_ = cv::Mat::zeros(1, 5, CV_64F);
    c.R_ = cv::Mat::eye(3, 3, CV_64F);
    c.T_ = (cv::Mat_<double>(3, 1) << -baseline_m, 0, 0);
    c.origin_ = "rectified";
    return c;
}

struct StereoCalibration::RemapMaps {
    std::once_flag built;
    cv::Mat leftX, leftY, rightX, rightY;
};

StereoCalibration StereoCalibration::fromRaw(cv::Size size, const cv::Mat& M1in, const cv::Mat& D1in,
                                             const cv::Mat& M2in, const cv::Mat& D2in, const cv::Mat& Rin,
                                             const cv::Mat& Tin, const std::string& origin) {
    // Shapes first: OpenCV asserts (with no file name) on matrices of the wrong size.
    if (M1in.total() != 9 || M2in.total() != 9 || Rin.total() != 9 || Tin.total() != 3)
        throw Error(origin + ": M1, M2 and R must be 3x3 and T must have 3 values");
    for (const cv::Mat* d : {&D1in, &D2in})
        if (size_t n = d->total(); n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
            throw Error(origin + ": distortion has " + std::to_string(n) + " coefficients (OpenCV takes 4, 5, 8, 12 or 14)");
    cv::Mat M1 = asDouble(M1in).reshape(1, 3), M2 = asDouble(M2in).reshape(1, 3);
    cv::Mat D1 = D1in.empty() ? cv::Mat::zeros(1, 5, CV_64F) : asDouble(D1in).reshape(1, 1);
    cv::Mat D2 = D2in.empty() ? cv::Mat::zeros(1, 5, CV_64F) : asDouble(D2in).reshape(1, 1);
    cv::Mat R = asDouble(Rin).reshape(1, 3), T = asDouble(Tin).reshape(1, 3);
    for (const cv::Mat* m : {&M1, &M2, &D1, &D2, &R, &T})
        if (!cv::checkRange(*m)) throw Error(origin + ": calibration contains NaN or infinite values");
    if (M1.at<double>(0, 0) <= 0 || M1.at<double>(1, 1) <= 0 || M2.at<double>(0, 0) <= 0 || M2.at<double>(1, 1) <= 0)
        throw Error(origin + ": focal lengths must be positive");
    if (size.width < 16 || size.height < 16 || size.width > kMaxImageSide_px || size.height > kMaxImageSide_px)
        throw Error(origin + ": image size " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                    " is not a camera's (each side 16 to " + std::to_string(kMaxImageSide_px) + " px)");
    if (std::abs(cv::determinant(R) - 1.0) > 1e-3 || cv::norm(R.t() * R, cv::Mat::eye(3, 3, CV_64F), cv::NORM_INF) > 1e-3)
        throw Error(origin + ": R is not a rotation matrix (det " + std::to_string(cv::determinant(R)) +
                    ", R^T R must be the identity)");
    double baselineNorm = cv::norm(T);
    if (baselineNorm < 1e-6) throw Error(origin + ": baseline is zero, the pair cannot be rectified");
    if (std::abs(T.at<double>(0)) < std::abs(T.at<double>(1)))
        throw Error(origin + ": the baseline is vertical; Heft needs a horizontal (left/right) pair");
    if (T.at<double>(0) > 0)
        throw Error(origin + ": the second camera is left of the first (T.x > 0): swap left and right");

    StereoCalibration c;
    c.size_ = size;
    c.M1_ = M1, c.M2_ = M2, c.D1_ = D1, c.D2_ = D2, c.R_ = R, c.T_ = T;
    c.origin_ = origin;
    bool distortionFree = cv::countNonZero(D1) == 0 && cv::countNonZero(D2) == 0;
    bool sameRows = M1.at<double>(0, 0) == M2.at<double>(0, 0) && M1.at<double>(1, 1) == M2.at<double>(1, 1) &&
                    M1.at<double>(1, 2) == M2.at<double>(1, 2);
    bool alreadyRectified = distortionFree && sameRows && nearlyIdentity(R) &&
                            std::abs(T.at<double>(1)) < 1e-12 && std::abs(T.at<double>(2)) < 1e-12;
    if (alreadyRectified) {
        c.fx_ = M1.at<double>(0, 0), c.fy_ = M1.at<double>(1, 1);
        c.cxLeft_ = M1.at<double>(0, 2), c.cxRight_ = M2.at<double>(0, 2), c.cy_ = M1.at<double>(1, 2);
        c.baseline_ = -T.at<double>(0);
        return c;
    }
    cv::Mat R1, R2, P1, P2, Q;
    cv::stereoRectify(M1, D1, M2, D2, size, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0, size);
    if (!cv::checkRange(P1) || !cv::checkRange(P2) || P1.at<double>(0, 0) <= 0)
        throw Error(origin + ": stereo rectification failed (degenerate geometry)");
    c.fx_ = P1.at<double>(0, 0), c.fy_ = P1.at<double>(1, 1);
    c.cxLeft_ = P1.at<double>(0, 2), c.cxRight_ = P2.at<double>(0, 2), c.cy_ = P1.at<double>(1, 2);
    c.baseline_ = -P2.at<double>(0, 3) / P2.at<double>(0, 0);
    if (!(c.baseline_ > 0)) throw Error(origin + ": rectification gave a non-positive baseline");
    c.R1_ = R1, c.R2_ = R2, c.P1_ = P1, c.P2_ = P2;
    c.maps_ = std::make_shared<RemapMaps>();
    return c;
}

StereoCalibration StereoCalibration::load(const std::string& path, cv::Size sizeHint) {
    if (!fs::exists(path)) throw Error(path + ": calibration file not found");
    fs::path p(path);
    // OpenCV's readers assert (cv::Exception, std::length_error) on malformed YAML: the message
    // names the file, not a line of OpenCV's source.
    try {
        if (fs::is_directory(p) || p.filename() == "sensor.yaml") return loadEuroc(path);
        std::ifstream in(path);
        std::string head((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        if (head.rfind("cam0=", 0) == 0 || head.find("\ncam0=") != std::string::npos) return loadMiddlebury(path);
        return loadOpenCv(path, sizeHint);
    } catch (const Error&) {
        throw;
    } catch (const cv::Exception& e) {
        throw Error(path + ": not a readable calibration (" + e.err + ")");
    } catch (const std::exception& e) {
        throw Error(path + ": not a readable calibration (" + e.what() + ")");
    }
}

StereoCalibration StereoCalibration::rectifiedGeometry() const {
    if (!needsRemap()) return *this;
    cv::Mat M1 = (cv::Mat_<double>(3, 3) << fx_, 0, cxLeft_, 0, fy_, cy_, 0, 0, 1);
    cv::Mat M2 = (cv::Mat_<double>(3, 3) << fx_, 0, cxRight_, 0, fy_, cy_, 0, 0, 1);
    cv::Mat T = (cv::Mat_<double>(3, 1) << -baseline_, 0, 0);
    return fromRaw(size_, M1, cv::Mat::zeros(1, 5, CV_64F), M2, cv::Mat::zeros(1, 5, CV_64F), cv::Mat::eye(3, 3, CV_64F),
                   T, origin_ + " (rectified)");
}

void StereoCalibration::save(const std::string& path) const {
    cv::FileStorage f(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    f << "image_width" << size_.width << "image_height" << size_.height;
    f << "M1" << M1_ << "D1" << D1_ << "M2" << M2_ << "D2" << D2_ << "R" << R_ << "T" << T_;
    writeFileAtomically(path, f.releaseAndGetString());
}

double StereoCalibration::depthAtDisparity(double d) const {
    double eff = d + (cxRight_ - cxLeft_);
    return eff > 0 ? fx_ * baseline_ / eff : 0.0;
}

Eigen::Vector3d StereoCalibration::triangulate(double xl, double yl, double xr) const {
    double eff = (xl - cxLeft_) - (xr - cxRight_);
    if (!(eff > 0)) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    double z = fx_ * baseline_ / eff;
    return {(xl - cxLeft_) * z / fx_, (yl - cy_) * z / fy_, z};
}

void StereoCalibration::rectify(const cv::Mat& left, const cv::Mat& right, cv::Mat& leftOut, cv::Mat& rightOut) const {
    if (!needsRemap()) {
        leftOut = left;
        rightOut = right;
        return;
    }
    if (left.size() != size_ || right.size() != size_)
        throw Error(origin_ + ": the calibration is for " + std::to_string(size_.width) + "x" + std::to_string(size_.height) +
                    " images, these are " + std::to_string(left.cols) + "x" + std::to_string(left.rows) + " and " +
                    std::to_string(right.cols) + "x" + std::to_string(right.rows));
    std::call_once(maps_->built, [&] {
        cv::initUndistortRectifyMap(M1_, D1_, R1_, P1_, size_, CV_32FC1, maps_->leftX, maps_->leftY);
        cv::initUndistortRectifyMap(M2_, D2_, R2_, P2_, size_, CV_32FC1, maps_->rightX, maps_->rightY);
    });
    cv::remap(left, leftOut, maps_->leftX, maps_->leftY, cv::INTER_LINEAR);
    cv::remap(right, rightOut, maps_->rightX, maps_->rightY, cv::INTER_LINEAR);
}

}  // namespace heft
