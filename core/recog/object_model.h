#pragma once
// The all-aspect object model (issue 22): one 3D model per object in the held object's own frame.
// While teaching, the arm holds the object rigidly, so the gripper's reported pose at a snapshot
// (Snapshot::cameraFromGripper) carries that snapshot's features into the gripper's frame,
// whatever the wrist turned in between: faces seen minutes apart, sharing no trajectory, land in
// one model. The reported pose is not exact (latency, noise, the object slipping in the grasp),
// so each snapshot is then refined by a robust rigid fit (RANSAC) to the model its predecessors
// built, where they share enough points, within a bounded correction. Features of one physical
// point (the same trajectory, or a descriptor match at the same model position) share a point
// id; features that look alike but lie apart stay two points. The gripper's frame is the object's
// only while it holds it one way: each grasp (set.graspOf, a teaching session) is modelled in its
// own gripper frame and then registered to the object's model by the points they share, with no
// bound on the motion between them (a regrasp may turn the object any way).
#include "core/db/object_database.h"
#include "core/recog/recognition_params.h"

#include <map>
#include <string>
#include <vector>

namespace heft {

// Made only from the recognition parameters (recog.*): the ones mapped have no second default here.
struct ObjectModelParams {
    explicit ObjectModelParams(const RecognitionParams& recog);
    double tolerance_m;               // a point agrees with the model this closely (recog.ransac_m / 2)
    int min_shared = 4;               // points a snapshot must share with the model to be refined
    double ratio;                     // descriptor match: Lowe's ratio against another point (recog.ratio)
    double max_distance;              // descriptor match: SIFT units, 0 for none (recog.max_distance)
    double max_correction_m = 0.02;   // the refinement moves a snapshot at most this far ...
    double max_correction_deg = 10.0; // ... and turns it at most this much (grasp slip, pose error)
    double min_residual_gain = 0.3;   // ... and only when it shrinks its inliers' RMS distance to the
                                      // model by this fraction of what the reported pose leaves
    int min_grasp_shared = 8;         // points a later grasp's model must share with the object's,
                                      // agreeing with one rigid motion, to be registered to it

    // The model the recognizer builds with these recognition parameters.
    static ObjectModelParams from(const RecognitionParams& recog) { return ObjectModelParams(recog); }
};

// A later grasp (teaching session) of an object, registered to the grasps before it or not, and why.
struct GraspRegistration {
    int64_t grasp = 0;   // its session
    int shared = 0;      // its points matched by descriptor to the object's model
    int agreeing = 0;    // of those, the most one rigid motion explains
    bool registered = false;  // agreeing >= min_grasp_shared: in the object's frame; else a view of its own
};

struct ObjectModelReport {
    int placed = 0;   // snapshots placed in their object's frame by the gripper pose
    int refined = 0;  // of them, corrected by the rigid fit
    int merged = 0;   // features joined to a model point by descriptor and position
    int grasps_registered = 0;  // later grasps (teaching sessions) brought into the object's frame
    int grasps_apart = 0;       // later grasps no rigid fit could register: each its own view
    std::vector<GraspRegistration> grasps;  // each later grasp, in order

    ObjectModelReport& operator+=(const ObjectModelReport& o) {
        placed += o.placed, refined += o.refined, merged += o.merged;
        grasps_registered += o.grasps_registered, grasps_apart += o.grasps_apart;
        grasps.insert(grasps.end(), o.grasps.begin(), o.grasps.end());
        return *this;
    }
};

// Rewrites `set` in place: every 3D feature of a snapshot with a known gripper pose
// (set.cameraFromGripperOf) gets its position in the gripper frame, its object's placed snapshots
// become one view (snapshotOf = the object's first placed snapshot), and pointOf joins the
// features of one physical point. Rows of other snapshots (no pose, image-learned) are untouched.
// perObject, when given, gets each object's share of the report (by object index).
ObjectModelReport placeInObjectFrame(db::ObjectFeatureSet& set, const ObjectModelParams& params,
                                     std::map<int, ObjectModelReport>* perObject = nullptr);

// What became of an object's later grasps, for an operator: "grasp 2 (session 7) registered to
// the first by 31 of its 45 shared points" or "... kept apart: 3 points shared, 8 needed (it is
// recognised as a view of its own)". Empty when the object has one grasp.
std::string describeGrasps(const ObjectModelReport& report, const ObjectModelParams& params);

}  // namespace heft
