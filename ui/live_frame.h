#pragma once
// What the engine thread hands the GUI for one frame: immutable once published.
#include <QImage>
#include <QMetaType>
#include <QLineF>
#include <QPointF>
#include <QRect>
#include <QSize>
#include <QString>
#include <QVector>
#include <QVector3D>

#include <memory>

namespace heft::ui {

struct LiveFeature {
    QPointF left, right;
    float depth_m = 0;
    QVector3D position_m;  // left camera frame
};

// A trajectory extended in this frame; label from its latest snapshot (-1: not snapshotted yet,
// else FeatureLabel: 0 arm, 1 object, 2 background).
struct LiveTrack {
    qint64 id = 0;
    QPointF head;
    QVector<QPointF> trail;  // oldest first
    QVector<QVector3D> trail_m;  // the same, left camera frame
    QVector3D head_m;
    int label = -1;
    qint64 length = 0;
    QString why;  // the reason for its label (from its latest snapshot)
};

struct LiveSnapshotFeature {
    QPointF at;
    QVector3D position_m;  // left camera frame
    int label = 1;
};

// A recognised object in this frame (preview with recognition on).
struct LiveDetection {
    QString object;
    int matches = 0, inliers = 0;
    QVector<QPointF> inliers_px;
    QVector3D position_m;
    // The rotation from the learned view to the scene, as an axis and an angle.
    QVector3D rotationAxis;
    double rotation_deg = 0;
    // Where a robot would go for it: the position in the arm's base frame (the simulated rig's
    // world, or a live camera's hand-eye file), when that is known.
    bool inBase = false;
    QVector3D positionBase_m;
    // With a model taught by the arm (its views in the gripper's frame as it held the object): the
    // object's own frame in the base frame, the gripper's position when it held it and the turn of
    // its x axis about the base's vertical (what a pick needs from a table).
    bool objectPose = false;
    QVector3D objectOriginBase_m;
    double objectYawBase_deg = 0;
};

struct LiveFrame {
    qint64 index = 0;
    double time_s = 0;
    QImage left, right;
    QVector<LiveFeature> features;
    int leftSift = 0, rightSift = 0;
    int stereoFeatures = 0;  // Algorithm 1's matches this frame (teaching draws tracks, not `features`)
    double siftMs = 0, matchMs = 0, trackMs = 0, snapshotMs = 0, totalMs = 0;  // per stage, this frame
    QPointF gripperImage;  // the reported gripper position projected into the left image
    QVector3D gripperCamera_m;        // the same, left camera frame
    QVector<QLineF> workspaceEdges;   // the workspace box's 12 edges in the left image
    QRect siftRegionLeft, siftRegionRight;  // teaching: where SIFT looked (null: the whole image)
    QVector<QVector3D> workspaceCorners_m;  // its 8 corners, left camera frame (bit k of i: max along axis k)
    // The rig, for the camera and arm panels.
    QString source;
    QSize resolution;
    double frameRate_hz = 0, focal_px = 0, baseline_m = 0;
    bool rectified = true;
    QVector3D gripper_m;         // reported gripper position, world frame
    QVector3D gripperRpy_deg;    // its reported orientation: roll, pitch, yaw (world frame)
    bool armMoving = false;
    QVector3D workspaceMin_m, workspaceMax_m;
    double maxSpeed_mps = 0, commandedSpeed_mps = 0;
    double pathSide_m = 0;  // the square path's side
    // Teaching sessions only:
    QString session;                         // "arm training" / "teaching NAME"; empty in preview
    QVector<LiveTrack> tracks;
    QVector<LiveSnapshotFeature> snapshot;   // the features of a snapshot taken in this frame
    int snapshots = 0, plannedSnapshots = 0;
    qint64 processedFrames = 0, droppedFrames = 0;  // so far; dropped: delivered, never processed
    int objectFeatures = 0, armFeatures = 0, rejectedFeatures = 0;  // totals so far
    QVector<LiveDetection> detections;
    QString recognitionNote;  // why recognition is not running, when it is not
    // Sources other than the simulated rig, and recording.
    bool hasArm = true;             // the source reports arm states (the rig, recordings of it)
    double pairingError_ms = -1;    // live cameras paired in software (-1: not paired)
    double cameraFps = 0;           // live cameras: the rate they deliver
    QString cameraState;            // live cameras: streaming / reconnecting
    QString recordingDir;           // where this frame was recorded, if it was
    qint64 recordedFrames = 0;
};

using LiveFramePtr = std::shared_ptr<const LiveFrame>;

}  // namespace heft::ui

Q_DECLARE_METATYPE(heft::ui::LiveFramePtr)
