#pragma once
// Recordings: plain folders other tools can read.
//   calib.yml            the rig's calibration (OpenCV stereo YAML: M1 D1 M2 D2 R T, image size)
//   meta.yml             source description, frame rate, left camera pose in the world (R_cw, t_cw),
//                        the arm's commanded speed and workspace box when an arm was recorded, and
//                        camera_arm_offset_s when a live session recorded it (its arm states are
//                        paired at that measured offset)
//   frames.csv           index,time_s,arm_x,arm_y,arm_z,arm_qw,arm_qx,arm_qy,arm_qz,arm_moving
//   left/000000.png      rectified left image of frame 0 (right/ likewise)
//   gt/labels/000000.png 16-bit surface id of each left pixel (simulated recordings only)
//   gt/depth/000000.png  16-bit depth of each left pixel, units of 0.1 mm, 0 = none
//   gt/surfaces.csv      id,class,name of every surface id
#include "hw/stereo_source.h"

#include <Eigen/Geometry>

#include <fstream>
#include <string>
#include <vector>

namespace heft::hw {

struct RecordingMeta {
    std::string description;
    double frameRate_hz = 15.0;
    Eigen::Matrix3d R_cw = Eigen::Matrix3d::Identity();  // world -> left camera
    Eigen::Vector3d t_cw = Eigen::Vector3d::Zero();
    double armSpeed_mps = 0;                      // the commanded speed of the arm's motion (0: none)
    std::optional<Eigen::AlignedBox3d> workspace; // the gripper's workspace, world frame
    // The arm states were paired with the frames at a measured camera-arm offset (recorded by a
    // live session): a replay's feature region is the live session's.
    std::optional<double> cameraArmOffset_s;
};

class RecordingWriter {
public:
    // Creates dir (and its sub-folders); refuses a folder that already holds a recording. Frames
    // are written rectified, so calib.yml holds the rectified geometry of `calib`.
    RecordingWriter(const std::string& dir, const StereoCalibration& calib, const RecordingMeta& meta,
                    const std::vector<Surface>* surfaces);
    void write(const StereoFrame& frame, const GroundTruth* truth);
    int64_t framesWritten() const { return count_; }

private:
    std::string dir_;
    std::ofstream csv_;
    int64_t count_ = 0;
};

class RecordingSource : public StereoSource {
public:
    // Throws heft::Error naming the file when the folder is not a readable recording.
    explicit RecordingSource(const std::string& dir);
    std::string description() const override { return "recording " + dir_; }
    const StereoCalibration& calibration() const override { return calib_; }
    double frameRate_hz() const override { return meta_.frameRate_hz; }
    std::optional<StereoFrame> next() override;
    const GroundTruth* groundTruth() const override { return hasTruth_ ? &truth_ : nullptr; }
    const std::vector<Surface>* surfaces() const override { return hasTruth_ ? &surfaces_ : nullptr; }

    size_t frameCount() const { return rows_.size(); }
    const RecordingMeta& meta() const { return meta_; }
    bool hasGroundTruth() const { return hasTruth_; }

private:
    struct Row {
        int64_t index;
        double time;
        std::optional<ArmState> arm;
    };
    std::string dir_;
    StereoCalibration calib_;
    RecordingMeta meta_;
    std::vector<Row> rows_;
    size_t next_ = 0;
    bool hasTruth_ = false;
    std::vector<Surface> surfaces_;
    GroundTruth truth_;
};

std::string frameFileName(int64_t index);  // "000042.png"

}  // namespace heft::hw
