#pragma once
// A long-term 3D feature trajectory (paper 1, section 3.3): the features of one physical point
// followed over frames. Only its most recent feature (the head) is kept whole; older features
// keep their frame and 3D position, which is all the motion filter's path comparison needs.
#include "core/stereo_matcher.h"
#include "core/teach/descriptor.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <deque>

namespace heft {

struct PathPoint {
    int64_t frame = 0;
    double time_s = 0;
    Eigen::Vector3f position_m = Eigen::Vector3f::Zero();  // left camera frame
};

struct Trajectory {
    int64_t id = 0;
    StereoFeature head;                                 // the most recent feature
    std::array<float, kSiftDescriptorSize> descriptor;  // the head's descriptor
    int64_t headFrame = 0;
    double headTime_s = 0;                              // DetectTime of eq. 1
    std::deque<PathPoint> path;                         // most recent last, at most tracker.path_window points
    int64_t length = 0;                                 // features ever joined, path window or not
    Eigen::Vector3f snapshotPosition_m = Eigen::Vector3f::Zero();               // where it was at the previous snapshot
    // Votes of the arm database on its features at snapshot times (motion filter's arm test).
    int armVotes = 0, votes = 0;
    bool isArm() const { return votes > 0 && 2 * armVotes > votes; }
};

}  // namespace heft
