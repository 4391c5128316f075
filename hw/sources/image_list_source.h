#pragma once
// Stereo pairs read from image files: real datasets (EuRoC/ASL, Middlebury) and plain left/right
// folders, rectified on load with their calibration. One class, three ways to build its list.
#include "hw/stereo_source.h"

#include <memory>
#include <string>
#include <vector>

namespace heft::hw {

struct ImagePair {
    double time_s = 0;
    std::string left, right;  // file paths
};

class ImageListSource : public StereoSource {
public:
    ImageListSource(std::string description, StereoCalibration calib, std::vector<ImagePair> pairs,
                    double frameRate_hz);
    std::string description() const override { return description_; }
    const StereoCalibration& calibration() const override { return calib_; }
    double frameRate_hz() const override { return frameRate_; }
    // Throws heft::Error naming the file when an image is missing, unreadable or of the wrong size.
    std::optional<StereoFrame> next() override;
    size_t frameCount() const { return pairs_.size(); }

private:
    std::string description_;
    StereoCalibration calib_;
    std::vector<ImagePair> pairs_;
    double frameRate_;
    size_t next_ = 0;
};

// EuRoC/ASL: DIR (or DIR/mav0) with cam0|cam1/{data.csv, data/, sensor.yaml}. Frames of the two
// cameras are paired by equal timestamps; a frame without its partner is skipped, and said.
std::unique_ptr<ImageListSource> openEuroc(const std::string& dir);
// Middlebury 2014: DIR with im0.png, im1.png and calib.txt (one frame).
std::unique_ptr<ImageListSource> openMiddlebury(const std::string& dir);
// A folder with left/ and right/ sub-folders of images paired by sorted name (or files named
// left*/right* side by side), and a calibration: calibPath, or DIR/calib.yml.
std::unique_ptr<ImageListSource> openImageFolder(const std::string& dir, const std::string& calibPath,
                                                 double frameRate_hz);

}  // namespace heft::hw
