#pragma once
// The arm feature database (paper 1, section 3.4): the features a training run with an empty
// gripper snapshotted. A snapshot feature is an arm feature when its nearest database feature is
// closer than ratio x the second nearest (Lowe 2004). The FLANN KD-tree is built once, when the
// database is made.
//
// The database holds each arm point many times (once per training snapshot it took part in), so
// the "second nearest" is Lowe's own definition: the nearest feature of a *different* point (here:
// another training trajectory). Otherwise a point's own copies would make every ratio near 1.
#include "core/params.h"

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <memory>
#include <vector>

namespace cv::flann { class Index; }

namespace heft {

#define HEFT_ARM_PARAMS(X)                                                                                  \
    X(double, ratio, 0.8, "1", "Lowe's ratio: nearest / second-nearest arm-database distance below this is arm") \
    X(int, kd_trees, 4, "count", "FLANN randomised KD-trees of the arm database")                         \
    X(int, checks, 128, "count", "FLANN leaves searched per query (more: closer to exact)")             \
    X(int, neighbours, 24, "count", "Neighbours fetched per query to find the nearest of another point")  \
    X(double, same_point_distance, 250.0, "SIFT units",                                                   \
      "Database features this close are copies of one point (the tracker's descriptor threshold)")

struct ArmParams {
    HEFT_ARM_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "arm.");
    void validate() const;
};

struct RatioMatch {
    int nearest = -1;
    float nearestDistance = 0, secondDistance = 0;
    float ratio = NAN;  // nearest / second (NaN when the database has fewer than two features)
};

class ArmDatabase {
public:
    // descriptors: CV_32F, 128 columns, one row per arm feature; groups: the physical point
    // (training trajectory) of each row, or empty when every row is its own point. Throws
    // heft::Error when it is empty, of another descriptor size or type.
    ArmDatabase(cv::Mat descriptors, std::vector<int64_t> groups, ArmParams params = {});
    ~ArmDatabase();
    ArmDatabase(const ArmDatabase&) = delete;
    ArmDatabase& operator=(const ArmDatabase&) = delete;

    // Nearest and second nearest of each query row.
    std::vector<RatioMatch> match(const cv::Mat& queries) const;
    bool isArm(const RatioMatch& m) const { return m.ratio < params_.ratio; }
    size_t size() const { return size_t(descriptors_.rows); }
    size_t points() const { return points_; }  // distinct physical points
    const cv::Mat& descriptors() const { return descriptors_; }
    const ArmParams& params() const { return params_; }

private:
    void mergeCopies();
    cv::Mat descriptors_;
    std::vector<int64_t> groups_;  // point of each row, after merging copies
    size_t points_ = 0;
    ArmParams params_;
    std::unique_ptr<cv::flann::Index> index_;
};

}  // namespace heft
