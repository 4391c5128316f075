#include "core/rgbd/rgbd_features.h"

#include "core/error.h"

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <tuple>

namespace heft {

void RgbdFeatureParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_RGBD_FEATURE_PARAMS(HEFT_PARAM_BIND)
    set.addGroupRule(prefix, [this] { validate(); });
}

void RgbdFeatureParams::validate() const {
    const std::string prefix = "rgbd.";
    HEFT_RGBD_FEATURE_PARAMS(HEFT_PARAM_CHECK)
}

namespace {

// One keypoint's CyColor: a patch of side 2 R around it, in the keypoint's frame (rotated by its
// angle), split in 2x2 cells; each cell's histogram has 6 hue bins (soft, circular, weighted by
// saturation) and 2 grey levels (dark, bright) for the unsaturated pixels. L2-normalised, clipped
// at 0.2 and normalised again, as SIFT does, so that one saturated blob does not dominate.
void cyColor(const cv::Mat& hsv, const cv::KeyPoint& kp, const RgbdFeatureParams& p, float* out) {
    std::fill(out, out + kCyColorSize, 0.f);
    double R = std::max(4.0, p.cycolor_radius * kp.size);
    double a = kp.angle * M_PI / 180.0, ca = std::cos(a), sa = std::sin(a);
    constexpr int kSamples = 10;  // per side
    for (int iy = 0; iy < kSamples; ++iy)
        for (int ix = 0; ix < kSamples; ++ix) {
            double lx = (ix + 0.5) / kSamples * 2 - 1, ly = (iy + 0.5) / kSamples * 2 - 1;  // -1..1, keypoint frame
            double x = kp.pt.x + R * (lx * ca - ly * sa), y = kp.pt.y + R * (lx * sa + ly * ca);
            int px = int(std::lround(x)), py = int(std::lround(y));
            if (px < 0 || py < 0 || px >= hsv.cols || py >= hsv.rows) continue;
            const cv::Vec3b& v = hsv.at<cv::Vec3b>(py, px);
            double h = v[0] * 2.0, s = v[1] / 255.0, val = v[2] / 255.0;  // OpenCV hue is 0..180
            int cell = (ly > 0 ? 2 : 0) + (lx > 0 ? 1 : 0);
            float* hist = out + cell * 8;
            if (s < p.cycolor_grey_saturation) {
                hist[6 + (val > 0.5 ? 1 : 0)] += 1.f;
                continue;
            }
            double bin = h / 60.0 - 0.5;  // soft assignment between the two nearest hue bins
            int b0 = int(std::floor(bin));
            double w1 = bin - b0;
            hist[(b0 + 6) % 6] += float(s * (1 - w1));
            hist[(b0 + 7) % 6] += float(s * w1);
        }
    auto normalise = [&] {
        double n = 0;
        for (int i = 0; i < kCyColorSize; ++i) n += double(out[i]) * out[i];
        n = std::sqrt(n);
        if (n > 0)
            for (int i = 0; i < kCyColorSize; ++i) out[i] = float(out[i] / n);
    };
    normalise();
    for (int i = 0; i < kCyColorSize; ++i) out[i] = std::min(out[i], 0.2f);
    normalise();
}

// SIFT's orientation assignment for a given keypoint: the peak of a 36-bin histogram of gradient
// directions in a Gaussian window of 1.5 x its scale, in OpenCV's convention (degrees from +x
// towards +y, i.e. clockwise as seen: what SIFT's compute() rotates its descriptor by).
float dominantOrientation(const cv::Mat& grey, const cv::KeyPoint& kp) {
    double sigma = 1.5 * kp.size / 2.0;
    int r = int(std::ceil(3 * sigma));
    struct G { double angle, weight; };
    std::vector<G> grads;
    float hist[36] = {};
    int cx = int(std::lround(kp.pt.x)), cy = int(std::lround(kp.pt.y));
    for (int y = std::max(1, cy - r); y <= std::min(grey.rows - 2, cy + r); ++y)
        for (int x = std::max(1, cx - r); x <= std::min(grey.cols - 2, cx + r); ++x) {
            double dx = double(grey.at<uint8_t>(y, x + 1)) - grey.at<uint8_t>(y, x - 1);
            double dy = double(grey.at<uint8_t>(y + 1, x)) - grey.at<uint8_t>(y - 1, x);  // y down, as OpenCV's angle
            double w = std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2 * sigma * sigma)) * std::hypot(dx, dy);
            if (w <= 0) continue;
            double a = std::atan2(dy, dx) * 180.0 / M_PI;
            if (a < 0) a += 360;
            grads.push_back({a, w});
            hist[int(a / 10) % 36] += float(w);
        }
    int best = int(std::max_element(hist, hist + 36) - hist);
    // Refined as the weighted mean direction of the gradients within 20 degrees of the peak bin
    // (a histogram peak alone is off by up to half a bin, differently for different edges).
    double centre = best * 10 + 5, sx = 0, sy = 0;
    for (const auto& g : grads) {
        double d = std::remainder(g.angle - centre, 360.0);
        if (std::abs(d) > 20) continue;
        sx += g.weight * std::cos(g.angle * M_PI / 180), sy += g.weight * std::sin(g.angle * M_PI / 180);
    }
    double a = std::atan2(sy, sx) * 180.0 / M_PI;
    return float(a < 0 ? a + 360 : a);
}

}  // namespace

ObjectView extractObjectView(const cv::Mat& bgr, const cv::Mat& mask, const RgbdFeatureParams& p,
                             const std::vector<cv::KeyPoint>* at, const cv::Point2f* centreIn) {
    auto t0 = std::chrono::steady_clock::now();
    p.validate();
    if (mask.size() != bgr.size()) throw Error("the object mask is not the image's size");
    cv::Rect box = cv::boundingRect(mask);
    if (box.area() == 0) throw Error("the object mask is empty: nothing to learn or recognise");
    // Work on the mask's box (plus SIFT's border): SIFT's pyramid over 1600x1200 would cost 10x.
    cv::Rect roi = (box + cv::Size(64, 64) - cv::Point(32, 32)) & cv::Rect(0, 0, bgr.cols, bgr.rows);
    cv::Mat grey, hsv;
    cv::cvtColor(bgr(roi), grey, cv::COLOR_BGR2GRAY);
    cv::cvtColor(bgr(roi), hsv, cv::COLOR_BGR2HSV);
    cv::Mat m = mask(roi);
    cv::Moments mo = cv::moments(m, true);
    ObjectView view;
    cv::Point2f centre = centreIn ? *centreIn - cv::Point2f(float(roi.x), float(roi.y))
                                  : cv::Point2f(float(mo.m10 / mo.m00), float(mo.m01 / mo.m00));
    view.centre = centre + cv::Point2f(float(roi.x), float(roi.y));

    auto sift = cv::SIFT::create(0, 3, p.contrast_threshold);
    std::vector<cv::KeyPoint> kps;
    if (at) {
        for (auto k : *at) {
            k.pt -= cv::Point2f(float(roi.x), float(roi.y));
            k.angle = dominantOrientation(grey, k);
            kps.push_back(k);
        }
    } else {
        cv::Mat inner = m;
        if (p.mask_erode_px > 0)
            cv::erode(m, inner, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * p.mask_erode_px + 1, 2 * p.mask_erode_px + 1)));
        sift->detect(grey, kps, inner);
    }
    if (p.radial()) {
        // SIFT repeats a location once per dominant orientation; Radial gives each one direction.
        std::set<std::tuple<int, int, int>> seen;
        std::vector<cv::KeyPoint> unique;
        for (auto k : kps) {
            if (!seen.insert({int(std::lround(k.pt.x * 4)), int(std::lround(k.pt.y * 4)), k.octave}).second) continue;
            double dx = k.pt.x - centre.x, dy = k.pt.y - centre.y;
            // OpenCV's angle convention: degrees from +x towards +y (clockwise as seen).
            double ang = std::atan2(dy, dx) * 180.0 / M_PI;
            k.angle = float(ang < 0 ? ang + 360 : ang);
            unique.push_back(k);
        }
        kps.swap(unique);
    }
    cv::KeyPointsFilter::retainBest(kps, p.max_keypoints);
    cv::Mat desc;
    sift->compute(grey, kps, desc);
    view.gray = desc;
    view.color = cv::Mat(int(kps.size()), kCyColorSize, CV_32F);
    for (size_t i = 0; i < kps.size(); ++i) cyColor(hsv, kps[i], p, view.color.ptr<float>(int(i)));
    for (auto& k : kps) k.pt += cv::Point2f(float(roi.x), float(roi.y));
    view.keypoints = std::move(kps);
    view.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return view;
}

}  // namespace heft
