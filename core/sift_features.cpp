#include "core/sift_features.h"

#include "core/error.h"

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <thread>

namespace heft {

void SiftParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_SIFT_PARAMS(HEFT_PARAM_BIND)
}

ImageFeatures SiftExtractor::extract(const cv::Mat& image) const {
    if (image.empty()) throw Error("SIFT: empty image");
    cv::Mat grey;
    if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    else if (image.channels() == 4) cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
    else grey = image;
    if (grey.depth() != CV_8U) grey.convertTo(grey, CV_8U);
    // One detector per call: OpenCV's SIFT object is not documented as thread-safe.
    auto sift = cv::SIFT::create(params_.max_features, params_.octave_layers, params_.contrast_threshold,
                                 params_.edge_threshold, params_.sigma);
    ImageFeatures out;
    sift->detectAndCompute(grey, cv::noArray(), out.keypoints, out.descriptors);
    if (out.descriptors.empty()) out.descriptors.create(0, 128, CV_32F);
    return out;
}

void SiftExtractor::extractPair(const cv::Mat& left, const cv::Mat& right, ImageFeatures& outLeft,
                                ImageFeatures& outRight, double* leftMs, double* rightMs) const {
    using Clock = std::chrono::steady_clock;
    auto timed = [this](const cv::Mat& img, ImageFeatures& out, double* ms) {
        auto t0 = Clock::now();
        out = extract(img);
        if (ms) *ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    };
    if (!params_.parallel_pair) {
        timed(left, outLeft, leftMs);
        timed(right, outRight, rightMs);
        return;
    }
    std::exception_ptr rightError;
    std::thread worker([&] {
        try {
            timed(right, outRight, rightMs);
        } catch (...) {
            rightError = std::current_exception();
        }
    });
    try {
        timed(left, outLeft, leftMs);
    } catch (...) {
        worker.join();
        throw;
    }
    worker.join();
    if (rightError) std::rethrow_exception(rightError);
}

}  // namespace heft
