#pragma once
// One frame per object for the rigid check. Each snapshot's 3D points are in the camera frame of
// its own moment; the held object moved between snapshots, so a rigid transform can only be
// fitted to the matches of one snapshot at a time, and a test image's few features of the object
// spread over many snapshots. The trajectories that two snapshots share are the same physical
// points seen twice, and so are features whose descriptors match (Lowe's ratio, for the points a
// trajectory lost): a rigid transform between them (RANSAC) brings a snapshot into the frame of
// the others. Snapshots are added one by one to a growing model of the object (each point at the
// mean of its aligned sightings), the best-connected first.
#include "core/db/object_database.h"
#include "core/recog/recognition_params.h"

namespace heft {

// Made only from the recognition parameters (recog.*): no second default here.
struct ObjectFrameParams {
    explicit ObjectFrameParams(const RecognitionParams& recog)
        : tolerance_m(recog.ransac_m / 2), ratio(recog.ratio), max_distance(recog.max_distance) {}
    double tolerance_m;           // a shared point agrees with the transform this closely (recog.ransac_m / 2)
    int min_shared = 4;           // corresponding points a snapshot needs with the model (and agreeing)
    double ratio;                 // descriptor match: Lowe's ratio against another point (recog.ratio)
    double max_distance;          // descriptor match: SIFT units, 0 for none (recog.max_distance)
};

// Rewrites `set` in place: for each object, the positions of every snapshot that could be aligned
// are in its reference snapshot's frame (the one with most features), and their snapshotOf is the
// reference's id (one view for the rigid check). Image-learned features (no 3D) are left alone.
// Returns the number of snapshots merged into another's frame.
int alignSnapshotsPerObject(db::ObjectFeatureSet& set, const ObjectFrameParams& params);

}  // namespace heft
