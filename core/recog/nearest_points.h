#pragma once
// Lowe's ratio test between physical points rather than rows: the nearest descriptor and the
// nearest of *another* point (a point seen in several snapshots has several rows, which must not
// be each other's rival). Shared by the alignment of an object's snapshots (object_frame.h) and
// the all-aspect model (object_model.h).
#include <cstdint>

namespace heft {

struct NearestOfAnotherPoint {
    double best = 1e30, second = 1e30;
    int64_t point = -1;  // the nearest row's point (-1: none offered yet)

    void offer(double distance, int64_t ofPoint) {
        if (distance < best) {
            if (ofPoint != point) second = best;
            best = distance, point = ofPoint;
        } else if (distance < second && ofPoint != point) {
            second = distance;
        }
    }
    // The nearest is a match: within maxDistance (SIFT units) and ratio times closer than the rival.
    bool passes(double ratio, double maxDistance) const {
        return point >= 0 && best <= maxDistance && best < ratio * second;
    }
};

}  // namespace heft
