#include "core/sift_features.h"

#include "core/parallel_tasks.h"

#include "core/error.h"

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <opencv2/core/utility.hpp>

namespace heft {

void SiftParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_SIFT_PARAMS(HEFT_PARAM_BIND)
    set.addGroupRule(prefix, [this] { validate(); });
}

void SiftParams::validate() const {
    const std::string prefix = "sift.";
    HEFT_SIFT_PARAMS(HEFT_PARAM_CHECK)
    if (min_image_side > 0 && max_image_side > 0 && min_image_side > max_image_side)
        throw Error("sift.min_image_side (" + std::to_string(min_image_side) + " px) must not exceed sift.max_image_side (" +
                    std::to_string(max_image_side) + " px)");
}

namespace {
// Smaller than this on a side, SIFT's octaves (the first one doubled) have nothing to search.
constexpr int kMinRegionSide_px = 16;
}  // namespace

ImageFeatures SiftExtractor::extract(const cv::Mat& whole, const cv::Rect* region) const {
    if (whole.empty()) throw Error("SIFT: empty image");
    cv::Rect area(0, 0, whole.cols, whole.rows);
    if (region) area &= *region;
    if (area.width < kMinRegionSide_px || area.height < kMinRegionSide_px) {
        ImageFeatures none;
        none.descriptors.create(0, 128, CV_32F);
        return none;
    }
    const cv::Mat image = whole(area);
    cv::Mat grey;
    if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    else if (image.channels() == 4) cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
    else grey = image;
    if (grey.depth() != CV_8U) grey.convertTo(grey, CV_8U);
    // One detector per call: OpenCV's SIFT object is not documented as thread-safe.
    auto sift = cv::SIFT::create(params_.max_features, params_.octave_layers, params_.contrast_threshold,
                                 params_.edge_threshold, params_.sigma);
    ImageFeatures out;
    const int longSide = std::max(grey.cols, grey.rows);
    if (params_.max_image_side > 0 && longSide > params_.max_image_side) {
        out.pixelScale = double(longSide) / params_.max_image_side;
        cv::Mat small;
        cv::resize(grey, small, cv::Size(), 1 / out.pixelScale, 1 / out.pixelScale, cv::INTER_AREA);
        grey = small;
    } else if (params_.min_image_side > 0 && longSide < params_.min_image_side) {
        out.pixelScale = double(longSide) / params_.min_image_side;
        cv::Mat large;
        cv::resize(grey, large, cv::Size(), 1 / out.pixelScale, 1 / out.pixelScale, cv::INTER_CUBIC);
        grey = large;
    }
    sift->detectAndCompute(grey, cv::noArray(), out.keypoints, out.descriptors);
    if (out.descriptors.empty()) out.descriptors.create(0, 128, CV_32F);
    if (out.pixelScale != 1) {
        // Pixel centres: working pixel (x) covers original pixels around (x + 0.5) * s - 0.5.
        const float s = float(out.pixelScale);
        for (auto& k : out.keypoints) k.pt = (k.pt + cv::Point2f(0.5f, 0.5f)) * s - cv::Point2f(0.5f, 0.5f), k.size *= s;
    }
    if (area.x != 0 || area.y != 0) {
        const cv::Point2f offset(float(area.x), float(area.y));
        for (auto& k : out.keypoints) k.pt += offset;
    }
    return out;
}

void SiftExtractor::extractPair(const cv::Mat& left, const cv::Mat& right, ImageFeatures& outLeft,
                                ImageFeatures& outRight, double* leftMs, double* rightMs, const cv::Rect* leftRegion,
                                const cv::Rect* rightRegion) const {
    using Clock = std::chrono::steady_clock;
    auto timed = [this](const cv::Mat& img, const cv::Rect* region, ImageFeatures& out, double* ms) {
        auto t0 = Clock::now();
        out = extract(img, region);
        if (ms) *ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    };
    if (!params_.parallel_pair) {
        timed(left, leftRegion, outLeft, leftMs);
        timed(right, rightRegion, outRight, rightMs);
        return;
    }
    // Two tasks (core/parallel_tasks.h): the images and SIFT's own inner loops share the cores.
    runTasks(2, [&](int i) {
        if (i == 0) timed(left, leftRegion, outLeft, leftMs);
        else timed(right, rightRegion, outRight, rightMs);
    });
}

}  // namespace heft
