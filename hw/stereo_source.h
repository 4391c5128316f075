#pragma once
// Where stereo frames come from: the simulated rig, a recording, later live cameras.
#include "core/calibration.h"
#include "core/frame.h"
#include "core/ground_truth.h"

#include <optional>
#include <string>

namespace heft::hw {

class StereoSource {
public:
    virtual ~StereoSource() = default;
    virtual std::string description() const = 0;
    virtual const StereoCalibration& calibration() const = 0;
    virtual double frameRate_hz() const = 0;
    // The next rectified frame, or nothing at the end of the source. Throws heft::Error on a
    // broken source (a missing file, a camera that stopped).
    virtual std::optional<StereoFrame> next() = 0;
    // Ground truth of the frame last returned by next(), when the source has it. Reading it
    // still needs eval's key: only evaluation can look inside.
    virtual const GroundTruth* groundTruth() const { return nullptr; }
    virtual const std::vector<Surface>* surfaces() const { return nullptr; }
    // Live sources: when the frame last returned by next() was captured, on the monotonic clock
    // arm drivers stamp their states with (so the arm's pose can be looked up at that moment).
    virtual std::optional<double> captureClock_s() const { return std::nullopt; }
};

}  // namespace heft::hw
