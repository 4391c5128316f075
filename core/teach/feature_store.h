#pragma once
// The teaching results on disk until the SQLite object database lands: one OpenCV YAML file
// holding the arm feature database and every taught object's labelled snapshots. Saved whole to a
// temporary file and renamed, so an interrupted save never damages what was there.
#include "core/teach/arm_database.h"
#include "core/teach/refiner.h"
#include "core/teach/snapshot.h"

#include <opencv2/core/mat.hpp>

#include <optional>
#include <string>
#include <vector>

namespace heft {

// The arm features of a training session's snapshots (Background-labelled features left out).
ArmFeatures armFeaturesFrom(const std::vector<Snapshot>& snapshots, const std::string& source);

struct FeatureStore {
    std::optional<ArmFeatures> arm;
    std::vector<TaughtObject> objects;

    // A missing file is an empty store; a file that is not a Heft store throws heft::Error.
    static FeatureStore load(const std::string& path);
    void save(const std::string& path) const;
    TaughtObject* object(const std::string& name);
};

}  // namespace heft
