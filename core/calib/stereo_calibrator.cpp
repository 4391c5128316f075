#include "core/calib/stereo_calibrator.h"
#include "core/io/image_file.h"

#include "core/error.h"
#include "core/io/yaml_file.h"
#include "core/io/atomic_file.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>

namespace fs = std::filesystem;

namespace heft {

std::vector<std::pair<std::string, std::string>> stereoImagePairs(const std::string& listOrFolder) {
    std::vector<std::pair<std::string, std::string>> pairs;
    if (fs::is_directory(listOrFolder)) {
        std::map<std::string, std::string> left, right;
        for (const auto& e : fs::directory_iterator(listOrFolder)) {
            std::string name = e.path().filename().string();
            if (name.rfind("left", 0) == 0) left[name.substr(4)] = e.path().string();
            else if (name.rfind("right", 0) == 0) right[name.substr(5)] = e.path().string();
        }
        for (const auto& [key, l] : left)
            if (auto it = right.find(key); it != right.end()) pairs.emplace_back(l, it->second);
        if (pairs.empty()) throw Error(listOrFolder + ": no leftNN/rightNN image pairs in the folder");
        return pairs;
    }
    cv::FileStorage fs = openYamlFile(listOrFolder, "OpenCV image list");
    cv::FileNode list = fs.getFirstTopLevelNode();
    if (list.type() != cv::FileNode::SEQ) throw Error(listOrFolder + ": its first node is not a list of images");
    std::vector<std::string> files;
    for (const auto& n : list) files.push_back((fs::path(listOrFolder).parent_path() / std::string(n)).string());
    if (files.size() % 2) throw Error(listOrFolder + ": an odd number of images (left, right, left, ... expected)");
    for (size_t i = 0; i < files.size(); i += 2) pairs.emplace_back(files[i], files[i + 1]);
    return pairs;
}

bool detectChessboard(const cv::Mat& grey, const ChessboardSpec& board, std::vector<cv::Point2f>& corners) {
    const cv::TermCriteria subpix(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01);
    if (!cv::findChessboardCorners(grey, board.innerCorners, corners,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
        return false;
    cv::cornerSubPix(grey, corners, cv::Size(11, 11), cv::Size(-1, -1), subpix);
    return true;
}

StereoCalibrationResult calibrateStereo(const std::vector<std::pair<std::string, std::string>>& pairs,
                                        const ChessboardSpec& board) {
    cv::Size size;
    std::vector<ChessboardView> views;
    std::vector<std::string> rejected;
    for (const auto& [lp, rp] : pairs) {
        cv::Mat images[2] = {readImageFile(lp, cv::IMREAD_GRAYSCALE), readImageFile(rp, cv::IMREAD_GRAYSCALE)};
        for (int k = 0; k < 2; ++k)
            if (images[k].empty()) throw Error((k ? rp : lp) + ": missing or not an image");
        if (size.empty()) size = images[0].size();
        for (int k = 0; k < 2; ++k)
            if (images[k].size() != size)
                throw Error((k ? rp : lp) + ": " + std::to_string(images[k].cols) + "x" + std::to_string(images[k].rows) +
                            ", the first image is " + std::to_string(size.width) + "x" + std::to_string(size.height));
        ChessboardView v;
        v.name = fs::path(lp).filename().string();
        bool found = true;
        for (int k = 0; k < 2 && found; ++k) {
            found = detectChessboard(images[k], board, k ? v.right : v.left);
            if (!found) rejected.push_back(fs::path(k ? rp : lp).filename().string() + ": no whole chessboard found");
        }
        if (found) views.push_back(std::move(v));
    }
    if (views.size() < 3)
        throw Error("only " + std::to_string(views.size()) + " of " + std::to_string(pairs.size()) +
                    " pairs show the whole " + std::to_string(board.innerCorners.width) + "x" +
                    std::to_string(board.innerCorners.height) + " board in both images; calibration needs 3");
    StereoCalibrationResult r = calibrateStereoViews(views, size, board);
    r.rejected = rejected;
    return r;
}

StereoCalibrationResult calibrateStereoViews(const std::vector<ChessboardView>& views, cv::Size imageSize,
                                             const ChessboardSpec& board) {
    StereoCalibrationResult r;
    r.imageSize = imageSize;
    if (views.size() < 3)
        throw Error("calibration needs at least 3 views of the whole board in both images, there are " +
                    std::to_string(views.size()));
    std::vector<cv::Point3f> model;
    for (int y = 0; y < board.innerCorners.height; ++y)
        for (int x = 0; x < board.innerCorners.width; ++x)
            model.emplace_back(float(x * board.square_m), float(y * board.square_m), 0.f);
    std::vector<std::vector<cv::Point2f>> leftCorners, rightCorners;
    std::vector<std::vector<cv::Point3f>> objectPoints;
    for (const auto& v : views) {
        if (v.left.size() != model.size() || v.right.size() != model.size())
            throw Error(v.name + ": the view's corners are not those of a " + std::to_string(board.innerCorners.width) +
                        "x" + std::to_string(board.innerCorners.height) + " board");
        leftCorners.push_back(v.left), rightCorners.push_back(v.right), objectPoints.push_back(model);
    }
    // The same view twice adds no constraint and makes the fit look better determined than it is.
    for (size_t a = 0; a < views.size(); ++a)
        for (size_t b = a + 1; b < views.size(); ++b) {
            double most = 0;
            for (size_t k = 0; k < model.size(); ++k)
                most = std::max({most, double(cv::norm(views[a].left[k] - views[b].left[k])),
                                 double(cv::norm(views[a].right[k] - views[b].right[k]))});
            if (most < 0.5)
                throw Error(views[b].name + " shows the board exactly as " + views[a].name +
                            " does (the same pair twice?): each view must move the board");
        }
    r.pairsFound = r.pairsUsed = int(views.size());
    // Each camera first (square pixels, as OpenCV's calibration sample with -a 1), then the pair
    // with those intrinsics fixed: the extrinsics are fitted to well-determined cameras.
    std::vector<cv::Mat> rv, tv;
    for (auto* cam : {&r.left, &r.right}) {
        cam->K = cv::Mat::eye(3, 3, CV_64F);
        cam->D = cv::Mat::zeros(1, 5, CV_64F);
        cam->rms = cv::calibrateCamera(objectPoints, cam == &r.left ? leftCorners : rightCorners, r.imageSize, cam->K,
                                       cam->D, rv, tv, cv::CALIB_FIX_ASPECT_RATIO);
    }
    cv::Mat perView;
    r.rms = cv::stereoCalibrate(objectPoints, leftCorners, rightCorners, r.left.K, r.left.D, r.right.K, r.right.D,
                                r.imageSize, r.R, r.T, r.E, r.F, perView, cv::CALIB_FIX_INTRINSIC,
                                cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6));
    if (!(r.rms <= board.maxRms_px))
        throw Error("the stereo calibration's reprojection error is " + std::to_string(r.rms) + " px, above " +
                    std::to_string(board.maxRms_px) + " px: not written (are left and right of one rig, and in order?)");
    if (r.T.at<double>(0) > 0)
        throw Error("the second camera of each pair is left of the first (T.x > 0): left and right are swapped");
    for (int i = 0; i < perView.rows; ++i)
        r.perViewError_px.push_back(std::sqrt((perView.at<double>(i, 0) * perView.at<double>(i, 0) +
                                               perView.at<double>(i, 1) * perView.at<double>(i, 1)) / 2));
    cv::stereoRectify(r.left.K, r.left.D, r.right.K, r.right.D, r.imageSize, r.R, r.T, r.R1, r.R2, r.P1, r.P2, r.Q,
                      cv::CALIB_ZERO_DISPARITY, 0);
    return r;
}

void saveStereoCalibration(const StereoCalibrationResult& r, const std::string& path) {
    cv::FileStorage f(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    f << "image_width" << r.imageSize.width << "image_height" << r.imageSize.height;
    f << "M1" << r.left.K << "D1" << r.left.D << "M2" << r.right.K << "D2" << r.right.D;
    f << "R" << r.R << "T" << r.T << "R1" << r.R1 << "R2" << r.R2 << "P1" << r.P1 << "P2" << r.P2 << "Q" << r.Q;
    f << "rms" << r.rms << "pairs_used" << r.pairsUsed;
    writeFileAtomically(path, f.releaseAndGetString());
}

void saveRosCameraInfo(const StereoCalibrationResult& r, int camera, const std::string& name, const std::string& path) {
    const CameraIntrinsics& c = camera ? r.right : r.left;
    const cv::Mat& rect = camera ? r.R2 : r.R1;
    const cv::Mat& proj = camera ? r.P2 : r.P1;
    auto row = [](const cv::Mat& m) {
        std::string s = "[";
        for (int i = 0; i < int(m.total()); ++i) s += (i ? ", " : "") + std::to_string(m.at<double>(i));
        return s + "]";
    };
    std::ostringstream out;
    out << "image_width: " << r.imageSize.width << "\nimage_height: " << r.imageSize.height << "\ncamera_name: " << name
        << "\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: " << row(c.K.reshape(1, 1))
        << "\ndistortion_model: plumb_bob\ndistortion_coefficients:\n  rows: 1\n  cols: 5\n  data: " << row(c.D.reshape(1, 1))
        << "\nrectification_matrix:\n  rows: 3\n  cols: 3\n  data: " << row(rect.reshape(1, 1))
        << "\nprojection_matrix:\n  rows: 3\n  cols: 4\n  data: " << row(proj.reshape(1, 1)) << "\n";
    writeFileAtomically(path, out.str());
}

}  // namespace heft
