#include "core/calib/hand_eye.h"

#include "core/error.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace heft {

namespace {

constexpr double kDeg = 180.0 / M_PI;
// Relative rotations smaller than this say nothing about an axis; axes closer than this to
// each other are one axis (Tsai's condition: at least two motions with non-parallel axes).
constexpr double kMinTurn_deg = 2.0;
constexpr double kMinAxisAngle_deg = 10.0;

cv::Mat greyOf(const cv::Mat& img) {
    if (img.channels() == 1) return img;
    cv::Mat g;
    cv::cvtColor(img, g, cv::COLOR_BGR2GRAY);
    return g;
}

// Corners with the sub-pixel window sized to the board as it is seen (a window wider than a
// square pulls corners towards their neighbours).
bool findCorners(const cv::Mat& grey, const ChessboardSpec& board, std::vector<cv::Point2f>& corners) {
    if (!cv::findChessboardCorners(grey, board.innerCorners, corners,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
        return false;
    double spacing = 1e9;
    for (int j = 0; j < board.innerCorners.height; ++j)
        for (int i = 0; i + 1 < board.innerCorners.width; ++i) {
            size_t k = size_t(j * board.innerCorners.width + i);
            spacing = std::min(spacing, double(cv::norm(corners[k + 1] - corners[k])));
        }
    int half = std::clamp(int(spacing * 0.4), 2, 11);
    cv::cornerSubPix(grey, corners, cv::Size(half, half), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 0.001));
    return true;
}

std::vector<cv::Point3f> boardPoints(const ChessboardSpec& board) {
    std::vector<cv::Point3f> pts;
    for (int j = 0; j < board.innerCorners.height; ++j)
        for (int i = 0; i < board.innerCorners.width; ++i)
            pts.emplace_back(float(i * board.square_m), float(j * board.square_m), 0.f);
    return pts;
}

Eigen::Isometry3d isometry(const cv::Mat& R, const cv::Mat& t) {
    Eigen::Matrix3d r;
    Eigen::Vector3d v;
    cv::cv2eigen(R, r);
    cv::cv2eigen(t, v);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = r;
    T.translation() = v;
    return T;
}

void split(const Eigen::Isometry3d& T, cv::Mat& R, cv::Mat& t) {
    Eigen::Matrix3d r = T.linear();
    Eigen::Vector3d v = T.translation();
    cv::eigen2cv(r, R);
    cv::eigen2cv(v, t);
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The mean of rigid transforms (rotations by their quaternions' average, close to each other).
Eigen::Isometry3d meanTransform(const std::vector<Eigen::Isometry3d>& Ts) {
    Eigen::Vector4d q = Eigen::Vector4d::Zero();
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    Eigen::Quaterniond first(Ts.front().linear());
    for (const auto& T : Ts) {
        Eigen::Quaterniond qi(T.linear());
        if (qi.dot(first) < 0) qi.coeffs() *= -1;
        q += qi.coeffs();
        t += T.translation();
    }
    Eigen::Quaterniond mean;
    mean.coeffs() = q.normalized();
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = mean.toRotationMatrix();
    out.translation() = t / double(Ts.size());
    return out;
}

}  // namespace

double rotationError_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * kDeg;
}

double translationError_mm(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return (a.translation() - b.translation()).norm() * 1000.0;
}

std::optional<BoardPose> measureBoard(const cv::Mat& left, const cv::Mat& right, const StereoCalibration& calib,
                                      const ChessboardSpec& board, std::string& why) {
    std::vector<cv::Point2f> l, r;
    if (!findCorners(greyOf(left), board, l)) {
        why = "the board is not seen whole in the left image";
        return std::nullopt;
    }
    if (!findCorners(greyOf(right), board, r)) {
        why = "the board is not seen whole in the right image";
        return std::nullopt;
    }
    const std::vector<cv::Point3f> object = boardPoints(board);
    cv::Matx33d K(calib.fx(), 0, calib.cxLeft(), 0, calib.fy(), calib.cy(), 0, 0, 1);
    cv::Mat rvec, tvec;
    if (!cv::solvePnP(object, l, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_IPPE)) {
        why = "no board pose fits the left image's corners";
        return std::nullopt;
    }
    cv::solvePnPRefineLM(object, l, K, cv::noArray(), rvec, tvec);
    cv::Mat R;
    cv::Rodrigues(rvec, R);
    BoardPose out{isometry(R, tvec), 0};
    // The right camera of the rectified pair: the left one moved by the baseline along x.
    double sum = 0;
    for (size_t k = 0; k < object.size(); ++k) {
        Eigen::Vector3d X = out.cameraFromBoard * Eigen::Vector3d(object[k].x, object[k].y, object[k].z);
        double x = calib.fx() * (X.x() - calib.baseline_m()) / X.z() + calib.cxRight();
        double y = calib.fy() * X.y() / X.z() + calib.cy();
        sum += (x - r[k].x) * (x - r[k].x) + (y - r[k].y) * (y - r[k].y);
    }
    out.rightError_px = std::sqrt(sum / double(object.size()));
    return out;
}

std::string degeneratePoses(const std::vector<Eigen::Isometry3d>& poses) {
    std::vector<Eigen::Vector3d> axes;
    for (size_t i = 0; i < poses.size(); ++i)
        for (size_t j = i + 1; j < poses.size(); ++j) {
            Eigen::AngleAxisd a(poses[i].linear().transpose() * poses[j].linear());
            if (a.angle() * kDeg >= kMinTurn_deg) axes.push_back(poses[i].linear() * a.axis());
        }
    if (axes.empty())
        return "the gripper does not turn between the poses (pure translations): the camera's rotation cannot be solved; "
               "the poses must turn the gripper about at least two different axes";
    for (const auto& a : axes)
        if (a.cross(axes.front()).norm() > std::sin(kMinAxisAngle_deg / kDeg)) return {};
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "the gripper turns about one axis only (%.2f, %.2f, %.2f): the translation along it cannot be solved; "
                  "the poses must turn the gripper about at least two different axes",
                  axes.front().x(), axes.front().y(), axes.front().z());
    return buf;
}

HandEyeResult solveHandEye(const std::vector<HandEyeSample>& samples, const StereoCalibration& calib,
                           const ChessboardSpec& board, const HandEyeLimits& limits) {
    HandEyeResult out;
    std::vector<Eigen::Isometry3d> baseFromGripper, cameraFromBoard;
    std::vector<size_t> usedIndex;
    for (const HandEyeSample& s : samples) {
        PoseResidual p;
        p.name = s.name;
        std::string why;
        if (auto b = measureBoard(s.left, s.right, calib, board, why)) {
            p.rightError_px = b->rightError_px;
            if (b->rightError_px > limits.maxRightError_px) {
                char buf[160];
                std::snprintf(buf, sizeof buf, "the right image sees the board %.2f px from where the left camera's pose puts it (limit %.2f px)",
                              b->rightError_px, limits.maxRightError_px);
                p.skipped = buf;
            } else {
                p.used = true;
                usedIndex.push_back(out.poses.size());
                baseFromGripper.push_back(s.baseFromGripper);
                cameraFromBoard.push_back(b->cameraFromBoard);
            }
        } else {
            p.skipped = why;
        }
        out.poses.push_back(p);
    }
    out.posesUsed = int(usedIndex.size());
    out.posesSkipped = int(samples.size()) - out.posesUsed;
    if (out.posesUsed < limits.minPoses)
        throw Error("hand-eye: the board was seen in " + std::to_string(out.posesUsed) + " of " +
                    std::to_string(samples.size()) + " poses; " + std::to_string(limits.minPoses) + " are needed");
    if (std::string d = degeneratePoses(baseFromGripper); !d.empty()) throw Error("hand-eye: " + d);

    std::vector<cv::Mat> Rg, tg, Rgi, tgi, Rb, tb;
    // Fresh matrices for each: a cv::Mat written again would change every copy pushed before.
    auto add = [](const Eigen::Isometry3d& T, std::vector<cv::Mat>& Rs, std::vector<cv::Mat>& ts) {
        cv::Mat R, t;
        split(T, R, t);
        Rs.push_back(R), ts.push_back(t);
    };
    for (size_t i = 0; i < baseFromGripper.size(); ++i) {
        add(baseFromGripper[i], Rg, tg);
        add(baseFromGripper[i].inverse(), Rgi, tgi);
        add(cameraFromBoard[i], Rb, tb);
    }
    struct Candidate {
        std::string method;
        Eigen::Isometry3d X, Y;  // base from camera, gripper from board
    };
    std::vector<Candidate> candidates;
    // Eye-to-hand with calibrateHandEye: the base-from-gripper transforms inverted in, the
    // camera's pose in the base out. The board in the gripper is then the mean over the poses.
    const std::pair<const char*, cv::HandEyeCalibrationMethod> handEye[] = {
        {"tsai", cv::CALIB_HAND_EYE_TSAI}, {"park", cv::CALIB_HAND_EYE_PARK}, {"horaud", cv::CALIB_HAND_EYE_HORAUD},
        {"andreff", cv::CALIB_HAND_EYE_ANDREFF}, {"daniilidis", cv::CALIB_HAND_EYE_DANIILIDIS}};
    for (const auto& [name, method] : handEye) {
        cv::Mat R, t;
        try {
            cv::calibrateHandEye(Rgi, tgi, Rb, tb, R, t, method);
        } catch (const cv::Exception&) {
            continue;
        }
        Eigen::Isometry3d X = isometry(R, t);
        if (!X.matrix().allFinite()) continue;
        std::vector<Eigen::Isometry3d> Ys;
        for (size_t i = 0; i < baseFromGripper.size(); ++i) Ys.push_back(baseFromGripper[i].inverse() * X * cameraFromBoard[i]);
        candidates.push_back({name, X, meanTransform(Ys)});
    }
    // Robot-world/hand-eye, both unknowns at once: camera_from_board = camera_from_base *
    // base_from_gripper * gripper_from_board is OpenCV's cTw = cTg gTb bTw with its gripper as
    // our base and its base as our gripper.
    const std::pair<const char*, cv::RobotWorldHandEyeCalibrationMethod> robotWorld[] = {
        {"shah", cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH}, {"li", cv::CALIB_ROBOT_WORLD_HAND_EYE_LI}};
    for (const auto& [name, method] : robotWorld) {
        cv::Mat Rw, tw, Rc, tc;
        try {
            cv::calibrateRobotWorldHandEye(Rb, tb, Rg, tg, Rw, tw, Rc, tc, method);
        } catch (const cv::Exception&) {
            continue;
        }
        Eigen::Isometry3d X = isometry(Rc, tc).inverse(), Y = isometry(Rw, tw).inverse();
        if (X.matrix().allFinite() && Y.matrix().allFinite()) candidates.push_back({name, X, Y});
    }
    if (candidates.empty()) throw Error("hand-eye: no OpenCV method solved the poses");

    // Each method scored by how well it predicts the board the camera saw: the board's centre
    // (mm) and its rotation (deg), medians over the poses.
    const Eigen::Vector3d centre((board.innerCorners.width - 1) * board.square_m / 2,
                                 (board.innerCorners.height - 1) * board.square_m / 2, 0);
    size_t best = 0;
    std::vector<std::vector<std::pair<double, double>>> perPose(candidates.size());
    for (size_t c = 0; c < candidates.size(); ++c) {
        std::vector<double> mm, deg;
        for (size_t i = 0; i < baseFromGripper.size(); ++i) {
            Eigen::Isometry3d predicted = candidates[c].X.inverse() * baseFromGripper[i] * candidates[c].Y;
            double e = (predicted * centre - cameraFromBoard[i] * centre).norm() * 1000.0;
            double a = rotationError_deg(predicted, cameraFromBoard[i]);
            mm.push_back(e), deg.push_back(a);
            perPose[c].push_back({e, a});
        }
        out.methods.push_back({candidates[c].method, median(mm), median(deg)});
        const auto& m = out.methods.back();
        const auto& b = out.methods[best];
        if (m.residual_mm < b.residual_mm - 1e-9 || (std::abs(m.residual_mm - b.residual_mm) <= 1e-9 && m.residual_deg < b.residual_deg))
            best = c;
    }
    out.method = candidates[best].method;
    out.baseFromCamera = candidates[best].X;
    out.gripperFromBoard = candidates[best].Y;
    out.residual_mm = out.methods[best].residual_mm;
    out.residual_deg = out.methods[best].residual_deg;
    for (size_t i = 0; i < usedIndex.size(); ++i) {
        out.poses[usedIndex[i]].position_mm = perPose[best][i].first;
        out.poses[usedIndex[i]].rotation_deg = perPose[best][i].second;
    }
    if (out.residual_mm > limits.maxResidual_mm || out.residual_deg > limits.maxResidual_deg) {
        char buf[256];
        std::snprintf(buf, sizeof buf, "median residual %.2f mm, %.3f deg is over the limit of %.2f mm, %.3f deg",
                      out.residual_mm, out.residual_deg, limits.maxResidual_mm, limits.maxResidual_deg);
        out.refused = buf;
    }
    return out;
}

}  // namespace heft
