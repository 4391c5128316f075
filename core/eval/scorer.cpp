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

std::vector<int8_t> Scorer::classifyStereo(const StereoFeatureSet& set, const GroundTruth& truth,
                                           const StereoCalibration& calib, double tol) {
    const cv::Mat& depth = truth.depth(key());
    std::vector<int8_t> out;
    out.reserve(set.features.size());
    for (const auto& f : set.features) {
        cv::Point p(int(std::lround(f.left.pt.x)), int(std::lround(f.left.pt.y)));
        float z = inside(depth, p) ? depth.at<float>(p) : 0.f;
        if (!(z > 0)) out.push_back(-1);
        else out.push_back(std::abs(f.disparity() - calib.disparityAtDepth(z)) > tol ? 1 : 0);
    }
    return out;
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
        // Only where the depth is smooth around the keypoint: at a depth edge the keypoint's
        // pixel and its blob may belong to different surfaces, and no one pair is "the" match.
        if (nearDepthEdge(truth, kl.pt)) continue;
        float xTrue = kl.pt.x - float(calib.disparityAtDepth(z));
        // The same physical feature seen by both cameras: a right keypoint at the true location
        // and of similar scale. OpenCV's SIFT gives one location several orientations, so among
        // those the nearest descriptor is the feature's twin.
        int best = -1;
        float bestDist = std::numeric_limits<float>::infinity();
        for (int j = 0; j < int(right.keypoints.size()); ++j) {
            const auto& kr = right.keypoints[j];
            if (std::hypot(kr.pt.x - xTrue, kr.pt.y - kl.pt.y) > tol) continue;
            if (std::abs(std::log(kr.size / kl.size)) >= 0.3f) continue;
            float d = dist(i, j);
            if (d < bestDist) bestDist = d, best = j;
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

bool Scorer::nearDepthEdge(const GroundTruth& truth, cv::Point2f pt, int radius) {
    const cv::Mat& depth = truth.depth(key());
    cv::Point p(int(std::lround(pt.x)), int(std::lround(pt.y)));
    float z = inside(depth, p) ? depth.at<float>(p) : 0.f;
    if (!(z > 0)) return true;
    for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx) {
            cv::Point q(p.x + dx, p.y + dy);
            float zq = inside(depth, q) ? depth.at<float>(q) : 0.f;
            if (!(zq > 0) || std::abs(zq - z) >= 0.02f * z) return true;
        }
    return false;
}

uint16_t Scorer::surfaceAt(const GroundTruth& truth, cv::Point2f pt) {
    const cv::Mat& labels = truth.labels(key());
    cv::Point p(int(std::lround(pt.x)), int(std::lround(pt.y)));
    return inside(labels, p) ? labels.at<uint16_t>(p) : 0;
}

std::vector<SurfaceClass> Scorer::classesAt(const GroundTruth& truth, const std::vector<Surface>& surfaces,
                                            const std::vector<cv::Point2f>& points) {
    std::vector<SurfaceClass> out;
    out.reserve(points.size());
    for (auto pt : points) {
        uint16_t id = surfaceAt(truth, pt);
        SurfaceClass c = SurfaceClass::Background;
        for (const auto& s : surfaces)
            if (s.id == id) c = s.cls;
        out.push_back(c);
    }
    return out;
}

cv::Mat Scorer::labelMask(const GroundTruth& truth, const std::vector<Surface>& surfaces,
                          const std::map<uint16_t, uint8_t>& valueOfSurface) {
    const cv::Mat& ids = truth.labels(key());
    std::vector<uint8_t> lut(65536, 0);
    for (const auto& s : surfaces) {
        auto it = valueOfSurface.find(s.id);
        if (it != valueOfSurface.end()) lut[s.id] = it->second;
    }
    cv::Mat mask(ids.size(), CV_8U);
    for (int y = 0; y < ids.rows; ++y) {
        const uint16_t* in = ids.ptr<uint16_t>(y);
        uint8_t* out = mask.ptr<uint8_t>(y);
        for (int x = 0; x < ids.cols; ++x) out[x] = lut[in[x]];
    }
    return mask;
}

}  // namespace heft::eval
