#pragma once
// The key that unlocks ground truth. Only the evaluation functions named here may make one.
namespace heft {
class GroundTruth;
}

namespace heft::eval {

class GroundTruthKey {
private:
    GroundTruthKey() = default;
    friend class Scorer;
    friend class TrackDrift;
};

}  // namespace heft::eval
