#pragma once
// What the object database stores, as plain values: the unit of export, import and merge.
#include "core/session_kind.h"
#include "core/teach/snapshot.h"

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace heft::db {

using heft::SessionKind;  // core/session_kind.h: one kind for the engine and the database
using heft::sessionKindFromName;
using heft::sessionKindName;

struct SessionRecord {
    int64_t id = 0;
    SessionKind kind = SessionKind::ObjectTeaching;
    std::string object;      // empty for arm training
    std::string source;      // what produced it (rig, recording, image file)
    std::string parameters;  // JSON of the parameters used
    std::string started, ended;  // ISO 8601 UTC; ended empty: interrupted or running
    int64_t frames = 0;
    double frameRate_hz = 0;
    std::vector<Snapshot> snapshots;
    bool complete() const { return !ended.empty(); }
};

struct ObjectRecord {
    int64_t id = 0;
    std::string name, notes, created;
};

// A test image with its ground-truth labels: mask value 0 background, 1 arm, k >= 2 the object
// classes[k]. Stereo test images have a right image and a rectified calibration.
struct LabelClass {
    std::string kind;    // "background", "arm" or "object"
    std::string object;  // for "object"
};
struct TestImage {
    int64_t id = 0;
    std::string name, source;
    cv::Mat left, right;      // BGR; right empty for a single image
    std::string calibration;  // JSON {"fx","fy","cx","cy","baseline_m"} of the rectified pair
    cv::Mat labels;           // CV_8U, the left image's size; empty: not labelled
    std::map<int, LabelClass> classes;
    std::string labelledBy;
};

struct ExperimentRecord {
    int64_t id = 0;
    std::string name, created, parameters, result;
};

// One view of an object learned from an RGB-D capture (paper 2).
struct RgbdViewRecord {
    int64_t id = 0;
    std::string object, created, source;
    std::string orientation = "radial";  // the keypoint orientation scheme of the descriptors
    cv::Mat gray, color;                 // CV_32F: 128 and 32 (CyColor) values per keypoint
    double x_m = 0, y_m = 0, z_m = 0;    // the object's centroid, depth sensor frame
    cv::Mat image;                       // the masked view it was learned from (may be empty)
};

struct DatabaseContents {
    std::vector<ObjectRecord> objects;
    std::vector<SessionRecord> sessions;
    int64_t armSession = 0;  // id in `sessions` of the active arm database (0: none)
    std::vector<TestImage> testImages;
    std::vector<ExperimentRecord> experiments;
    std::vector<RgbdViewRecord> rgbdViews;
};

// Current time as ISO 8601 UTC (for created/started/ended).
std::string nowIso8601();

}  // namespace heft::db
