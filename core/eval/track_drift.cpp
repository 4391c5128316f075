#include "core/eval/track_drift.h"

#include "core/error.h"
#include "core/eval/ground_truth_key.h"
#include "core/eval/scorer.h"

#include <opencv2/core/hal/hal.hpp>

#include <cmath>
#include <limits>

namespace heft::eval {

TrackDrift::TrackDrift(int maxGapFrames, double tolerance_m)
    : tolerance_m_(tolerance_m), descriptor_(size_t(std::max(0, maxGapFrames))), orientation_(descriptor_.size()) {
    if (maxGapFrames < 1) throw Error("the drift study needs a gap of at least 1 frame");
    if (!(tolerance_m > 0)) throw Error("the drift study needs a positive matching tolerance");
}

void TrackDrift::addFrame(const StereoFeatureSet& set, const GroundTruth& truth, const std::vector<Surface>& surfaces,
                          const StereoCalibration& calib, const Eigen::Vector3d& gripper_c) {
    const cv::Mat& depth = truth.depth(GroundTruthKey());
    std::vector<cv::Point2f> pts;
    for (const auto& f : set.features) pts.push_back(f.left.pt);
    std::vector<SurfaceClass> cls = Scorer::classesAt(truth, surfaces, pts);
    std::vector<Point> now;
    for (size_t i = 0; i < set.features.size(); ++i) {
        if (cls[i] != SurfaceClass::HeldObject) continue;
        const auto& kp = set.features[i].left;
        // At a depth edge the keypoint's blob straddles surfaces: no one point it describes.
        if (Scorer::nearDepthEdge(truth, kp.pt)) continue;
        float z = depth.at<float>(int(std::lround(kp.pt.y)), int(std::lround(kp.pt.x)));
        Eigen::Vector3d p(z * (kp.pt.x - calib.cxLeft()) / calib.fx(), z * (kp.pt.y - calib.cy()) / calib.fy(), z);
        Point q;
        q.offset_m = (p - gripper_c).cast<float>();
        q.size = kp.size, q.angle = kp.angle;
        const float* d = set.descriptors.ptr<float>(int(i));
        q.descriptor.assign(d, d + set.descriptors.cols);
        now.push_back(std::move(q));
    }
    held_ += now.size();
    const float tolSq = float(tolerance_m_ * tolerance_m_);
    for (size_t k = 0; k < history_.size(); ++k)
        for (const Point& a : now) {
            // The same point k + 1 frames ago: at the same offset, of similar scale; OpenCV gives
            // one location several orientations, and the nearest descriptor among them is its twin.
            float best = std::numeric_limits<float>::infinity();
            const Point* twin = nullptr;
            for (const Point& b : history_[k]) {
                if ((a.offset_m - b.offset_m).squaredNorm() > tolSq) continue;
                if (std::abs(std::log(a.size / b.size)) >= 0.3f) continue;
                float d = cv::hal::normL2Sqr_(a.descriptor.data(), b.descriptor.data(), int(a.descriptor.size()));
                if (d < best) best = d, twin = &b;
            }
            if (!twin) continue;
            descriptor_[k].push_back(std::sqrt(best));
            orientation_[k].push_back(float(orientationDifference(a.angle, twin->angle)));
        }
    history_.push_front(std::move(now));
    if (history_.size() > descriptor_.size()) history_.pop_back();
}

}  // namespace heft::eval
