#pragma once
// Arbitration between detections (a recognition stage): two detections that claim one image
// region, the one with the stronger evidence keeps it; the other is rejected, saying why.
#include "core/recog/detection.h"

#include <vector>

namespace heft {

// maxOverlap: recog.max_overlap, the share of the smaller region the two may share.
void arbitrate(std::vector<Detection>& detections, std::vector<Detection>& rejected, double maxOverlap);

}  // namespace heft
