#pragma once
// Per-frame ground truth of a simulated (or recorded simulated) frame: which surface each left
// pixel shows and its depth. Only evaluation may read it: the accessors take a GroundTruthKey,
// which only the evaluation code (core/eval) can construct, so an algorithm stage cannot read
// ground truth by accident. Writing it to disk and reading it back are the other two uses.
#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace heft {

// The class of a simulated surface.
enum class SurfaceClass : uint8_t { Background = 0, Table, Arm, Gripper, HeldObject, Distractor, Marker };
const char* surfaceClassName(SurfaceClass c);
SurfaceClass surfaceClassFromName(const std::string& name);  // throws heft::Error

struct Surface {
    uint16_t id = 0;
    SurfaceClass cls = SurfaceClass::Background;
    std::string name;
};

namespace eval { class GroundTruthKey; }

class GroundTruth {
public:
    GroundTruth() = default;
    // labels: CV_16UC1 surface ids (0 = nothing, far background); depth: CV_32FC1 metres (0 = none).
    GroundTruth(cv::Mat labels, cv::Mat depth) : labels_(std::move(labels)), depth_(std::move(depth)) {}

    bool empty() const { return labels_.empty(); }
    cv::Size size() const { return labels_.size(); }  // of both maps (load() refuses maps of two sizes)
    const cv::Mat& labels(const eval::GroundTruthKey&) const { return labels_; }
    const cv::Mat& depth(const eval::GroundTruthKey&) const { return depth_; }

    // Files of a recording: labels as 16-bit PNG, depth as 16-bit PNG in units of kDepthUnit_m.
    void save(const std::string& labelsPath, const std::string& depthPath) const;
    static GroundTruth load(const std::string& labelsPath, const std::string& depthPath);

    static constexpr double kDepthUnit_m = 1e-4;  // 0.1 mm: 16 bits cover 0 to 6.55 m

private:
    cv::Mat labels_;
    cv::Mat depth_;
};

}  // namespace heft
