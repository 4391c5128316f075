#include "core/eval/scorer.h"

#include "core/eval/ground_truth_key.h"

#include <opencv2/core/hal/hal.hpp>

#include <cmath>
#include <random>

namespace heft::eval {

void StereoScore::add(const StereoScore& o) {
    features += o.features;
    scored += o.scored;
    incorrect += o.incorrect;
    depthErrorSum += o.depthErrorSum;
    absDepthErrorSum_m += o.absDepthErrorSum_m;
}

namespace {

template <class TrueDisparityAt>
StereoScore score(const StereoFeatureSet& set, const StereoCalibration& calib, double tol, TrueDisparityAt&& at) {
    StereoScore s;
    s.features = set.features.size();
    for (const auto& f : set.features) {
        double dTrue = at(f.left.pt);
        if (!std::isfinite(dTrue)) continue;
        ++s.scored;
        if (std::abs(f.disparity() - dTrue) > tol) {
            ++s.incorrect;
            continue;
        }
        double zTrue = calib.depthAtDisparity(dTrue);
        if (zTrue > 0) {
            s.depthErrorSum += std::abs(f.position_m.z() - zTrue) / zTrue;
            s.absDepthErrorSum_m += std::abs(f.position_m.z() - zTrue);
        }
    }
    return s;
}

bool inside(const cv::Mat& m, cv::Point p) { return p.x >= 0 && p.y >= 0 && p.x < m.cols && p.y < m.rows; }

}  // namespace

StereoScore Scorer::scoreStereo(const StereoFeatureSet& set, const GroundTruth& truth, const StereoCalibration& calib,
                                double tol) {
    const cv::Mat& depth = truth.depth(key());
    return score(set, calib, tol, [&](cv::Point2f pt) {
        cv::Point p(int(std::lround(pt.x)), int(std::lround(pt.y)));
        if (!inside(depth, p)) return std::numeric_limits<double>::quiet_NaN();
        float z = depth.at<float>(p);
        return z > 0 ? calib.disparityAtDepth(z) : std::numeric_limits<double>::quiet_NaN();
    });
}

StereoScore Scorer::scoreStereo(const StereoFeatureSet& set, const cv::Mat& trueDisparity,
                                const StereoCalibration& calib, double tol) {
    return score(set, calib, tol, [&](cv::Point2f pt) {
        cv::Point p(int(std::lround(pt.x)), int(std::lround(pt.y)));
        if (!inside(trueDisparity, p)) return std::numeric_limits<double>::quiet_NaN();
        float d = trueDisparity.at<float>(p);
        return std::isfinite(d) && d > 0 ? double(d) : std::numeric_limits<double>::quiet_NaN();
    });
}

void Scorer::sampleThresholds(const ImageFeatures& left, const ImageFeatures& right, const GroundTruth& truth,
                              const StereoCalibration& calib, unsigned seed, ThresholdSamples& out, double tol) {
    const cv::Mat& depth = truth.depth(key());
    if (right.keypoints.empty()) return;
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> anyRight(0, int(right.keypoints.size()) - 1);
    auto dist = [&](int i, int j) {
        return std::sqrt(cv::hal::normL2Sqr_(left.descriptors.ptr<float>(i), right.descriptors.ptr<float>(j), 128));
    };
    for (int i = 0; i < int(left.keypoints.size()); ++i) {
        const auto& kl = left.keypoints[i];
        cv::Point p(int(std::lround(kl.pt.x)), int(std::lround(kl.pt.y)));
        if (!inside(depth, p)) continue;
        float z = depth.at<float>(p);
        if (!(z > 0)) continue;
        float xTrue = kl.pt.x - float(calib.disparityAtDepth(z));
        int best = -1;
        float bestErr = float(tol);
        for (int j = 0; j < int(right.keypoints.size()); ++j) {
            const auto& kr = right.keypoints[j];
            float err = std::hypot(kr.pt.x - xTrue, kr.pt.y - kl.pt.y);
            // Same location and similar scale: the same physical feature seen by both cameras.
            if (err <= bestErr && std::abs(std::log(kr.size / kl.size)) < 0.3f) bestErr = err, best = j;
        }
        if (best >= 0) {
            out.correspondingDescriptor.push_back(dist(i, best));
            out.correspondingOrientation.push_back(float(orientationDifference(kl.angle, right.keypoints[best].angle)));
        }
        int j = anyRight(rng);
        if (std::hypot(right.keypoints[j].pt.x - xTrue, right.keypoints[j].pt.y - kl.pt.y) > 3.0f) {
            out.randomDescriptor.push_back(dist(i, j));
            out.randomOrientation.push_back(float(orientationDifference(kl.angle, right.keypoints[j].angle)));
        }
    }
}

uint16_t Scorer::surfaceAt(const GroundTruth& truth, cv::Point2f pt) {
    const cv::Mat& labels = truth.labels(key());
    cv::Point p(int(std::lround(pt.x)), int(std::lround(pt.y)));
    return inside(labels, p) ? labels.at<uint16_t>(p) : 0;
}

}  // namespace heft::eval
