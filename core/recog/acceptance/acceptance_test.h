#pragma once
// The acceptance tests a candidate detection must pass once its geometry is fitted: each a named
// stage in a file of its own, with the parameters it reads. A test that refuses a candidate names
// itself (Detection::rejectedBy, the JSON's rejection "stage") and says why (rejectedBecause).
// The image path and the stereo path each run their list (pipelines.cpp); adding a test is one
// file and one line there.
#include "core/recog/detection.h"
#include "core/recog/recognition_params.h"

#include <opencv2/core/types.hpp>

#include <span>
#include <string>
#include <vector>

namespace heft {

// What a test may look at besides the candidate.
struct AcceptanceInput {
    const SceneFeatures& scene;
    const RecognitionParams& params;
    cv::Size model;  // the learned image's size (image path)
    int tests = 1;   // hypotheses tried in this scene, for the number of false alarms
};

struct AcceptanceTest {
    const char* name;                     // the stage's name
    std::vector<const char*> parameters;  // the recog.* parameters it reads, by their registry names
    // Empty when `d` passes; otherwise the reason. May fill in what it measures (d.logNfa).
    std::string (*check)(Detection& d, const AcceptanceInput& in);
};

// The stages before the acceptance tests, by the names their rejections carry.
inline constexpr const char* kStageMatches = "enough_matches";  // the ratio test's matches, per object and view
inline constexpr const char* kStageFit = "geometric_fit";       // a homography or rigid transform fits them
inline constexpr const char* kStageArbitration = "arbitration"; // two detections claim one region
inline constexpr const char* kStageLayout = "layout";           // a region's global layout (layout.h)

// Rejects `d` at `stage` for `reason`.
inline void reject(Detection& d, const char* stage, std::string reason) {
    d.rejectedBy = stage, d.rejectedBecause = std::move(reason);
}

// Both chance tests' answer: empty when d.logNfa is within maxLogNfa, else what chance could give.
std::string chanceReason(const Detection& d, double maxLogNfa);

// Runs `tests` in order; the first that refuses rejects `d`. True when all pass.
bool runAcceptance(std::span<const AcceptanceTest> tests, Detection& d, const AcceptanceInput& in);

// The pipelines' lists (pipelines.cpp).
std::span<const AcceptanceTest> imageAcceptanceTests();  // after a homography
std::span<const AcceptanceTest> rigidAcceptanceTests();  // after a rigid transform (stereo)

}  // namespace heft
