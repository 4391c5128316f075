#include "core/teach/teaching_engine.h"

#include "core/error.h"

#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <cmath>

namespace heft {

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double resolveArmSpeed(const TeachParams& p, const SessionSetup& s) {
    double v = p.tracker.arm_speed_mps > 0 ? p.tracker.arm_speed_mps : s.commandedSpeed_mps;
    if (!(v > 0))
        throw Error("ArmSpeed is unknown: the arm reports no commanded speed; set tracker.arm_speed_mps");
    return v;
}

}  // namespace


TeachingEngine::TeachingEngine(const TeachParams& params, SessionSetup setup)
    : params_(params),
      setup_(std::move(setup)),
      armSpeed_(resolveArmSpeed(params_, setup_)),
      stereo_(params_.sift, params_.stereo, setup_.calibration),
      tracker_(params_.tracker, armSpeed_),
      snapshotter_(params_.snapshot, armSpeed_, 1.0 / setup_.frameRate_hz),
      motion_(params_.motion, setup_.workspace, setup_.worldFromCamera) {
    params_.stereo.validate();
    params_.region.validate();
    if (!(setup_.frameRate_hz > 0)) throw Error("the session needs a positive frame rate");
    if (setup_.kind != SessionKind::ArmTraining && setup_.kind != SessionKind::ObjectTeaching)
        throw Error(std::string("the teaching engine runs arm training and object teaching, not ") + sessionKindName(setup_.kind));
    if (setup_.kind == SessionKind::ObjectTeaching && !setup_.armDatabase)
        throw Error("object teaching needs an arm feature database: run `heft train-arm` first");
}

void TeachingEngine::rememberGripper(const StereoFrame& frame) {
    if (!frame.arm || !setup_.worldFromCamera) return;
    const Eigen::Isometry3d cameraFromWorld = setup_.worldFromCamera->inverse();
    Eigen::Vector3d p = cameraFromWorld * frame.arm->position_m;
    const Eigen::Quaterniond q = Eigen::Quaterniond(cameraFromWorld.linear() * frame.arm->orientation.toRotationMatrix()).normalized();
    gripper_.push_back({frame.arm->time_s, p, q});
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = q.toRotationMatrix();
    pose.translation() = p;
    lastGripper_ = pose;
    // Keep what a path window plus the largest latency can reach.
    double keep_s = (params_.tracker.path_window + 2) / setup_.frameRate_hz + params_.motion.kinematics_max_lag_s;
    while (!gripper_.empty() && gripper_.back().time_s - gripper_.front().time_s > keep_s) gripper_.pop_front();
}

std::optional<StereoRegions> TeachingEngine::regionsFor(const StereoFrame& frame) const {
    if (!params_.region.gripper() || !frame.arm || !setup_.worldFromCamera) return std::nullopt;
    return gripperRegions(params_.region, setup_.calibration, *setup_.worldFromCamera, frame.arm->position_m, armSpeed_,
                          setup_.pairedAtMeasuredOffset);
}

std::shared_ptr<const FrameResult> TeachingEngine::process(const StereoFrame& frame) {
    auto t0 = std::chrono::steady_clock::now();
    auto r = std::make_shared<FrameResult>();
    r->frame = frame.index;
    r->time_s = frame.time_s;
    r->sessionFrame = sessionFrame_;
    if (sessionFrame_ == 0) snapshotter_.begin(frame.index), firstFrameIndex_ = frame.index;
    lastGripper_.reset();
    rememberGripper(frame);

    r->regions = regionsFor(frame);
    StereoFeatureSet set = stereo_.process(frame.left, frame.right, r->regions ? &*r->regions : nullptr);
    r->leftFeatures = set.leftCount, r->rightFeatures = set.rightCount, r->stereoFeatures = set.features.size();
    r->timings.sift_ms = set.sift_ms, r->timings.match_ms = set.match_ms;

    auto t1 = std::chrono::steady_clock::now();
    r->tracker = tracker_.update(set, frame.index, frame.time_s);
    r->liveTrajectories = tracker_.size();
    r->tracks = trackViews();
    r->timings.track_ms = msSince(t1);

    double turned_deg = 0;
    if (frame.arm) {
        if (!snapshotOrientation_) snapshotOrientation_ = frame.arm->orientation;
        turned_deg = snapshotOrientation_->angularDistance(frame.arm->orientation) * 180.0 / M_PI;
    }
    if (snapshotter_.due(frame.index - firstFrameIndex_, turned_deg)) {
        if (frame.arm) snapshotOrientation_ = frame.arm->orientation;
        auto t2 = std::chrono::steady_clock::now();
        auto s = takeSnapshot(frame.index, frame.time_s);
        // The image the operator reviews the snapshot on (a few ms per snapshot, not per frame).
        if (int q = params_.snapshot.image_quality; q > 0 && !frame.left.empty())
            cv::imencode(".jpg", frame.left, s->imageJpeg, {cv::IMWRITE_JPEG_QUALITY, q});
        r->timings.snapshot_ms = msSince(t2);
        snapshots_.push_back(s);
        r->snapshot = s;
    }
    ++sessionFrame_;
    r->timings.total_ms = msSince(t0);
    return r;
}

std::shared_ptr<Snapshot> TeachingEngine::takeSnapshot(int64_t frame, double time_s) {
    auto s = std::make_shared<Snapshot>();
    s->number = setup_.firstSnapshotNumber + int(snapshots_.size());
    s->frame = frame;
    s->time_s = time_s;
    s->imageSize = setup_.calibration.imageSize();
    s->cameraFromGripper = lastGripper_;
    std::vector<int64_t> ids = snapshotter_.take(tracker_, frame);
    s->descriptors.create(int(ids.size()), kSiftDescriptorSize, CV_32F);
    for (size_t i = 0; i < ids.size(); ++i) {
        const Trajectory* t = tracker_.find(ids[i]);
        SnapshotFeature f;
        f.feature = t->head;
        f.trajectoryId = t->id;
        std::copy(t->descriptor.begin(), t->descriptor.end(), s->descriptors.ptr<float>(int(i)));
        s->features.push_back(f);
    }
    label(*s);
    return s;
}

void TeachingEngine::label(Snapshot& s) {
    for (auto& f : s.features) f.inWorkspace = motion_.inWorkspace(f.feature.position_m);
    if (setup_.kind == SessionKind::ArmTraining) {
        // The gripper is empty: whatever moved inside the workspace is arm.
        for (auto& f : s.features) f.label = f.inWorkspace ? FeatureLabel::Arm : FeatureLabel::Background;
        return;
    }
    // Arm separation (section 3.4), and the arm votes that find the arm's trajectories (3.5).
    std::vector<RatioMatch> m = setup_.armDatabase->match(s.descriptors);
    for (size_t i = 0; i < s.features.size(); ++i) {
        auto& f = s.features[i];
        f.armRatio = m[i].ratio;
        f.armMatch = setup_.armDatabase->isArm(m[i]);
        Trajectory* t = tracker_.find(f.trajectoryId);
        ++t->votes;
        t->armVotes += f.armMatch;
        f.trajectoryArmVotes = int16_t(std::min(t->armVotes, 32767));
        f.trajectoryVotes = int16_t(std::min(t->votes, 32767));
    }
    std::vector<Eigen::Vector3f> positions;
    for (const auto& f : s.features) positions.push_back(f.feature.position_m.cast<float>());
    if (auto shape = setup_.armDatabase->alignShape(s.number, m, positions))
        for (size_t i = 0; i < s.features.size(); ++i)
            if (!s.features[i].armMatch) s.features[i].armShape = setup_.armDatabase->onArmShape(*shape, positions[i]);
    std::vector<const Trajectory*> arm;
    int64_t recent = s.frame - params_.tracker.path_window;
    tracker_.forEach([&](const Trajectory& t) {
        if (t.isArm() && t.headFrame >= recent) arm.push_back(&t);
    });
    if (!params_.motion.kinematics()) arm = motion_.consistentArm(arm, gripper_);
    for (auto& f : s.features) {
        if (f.inWorkspace && !f.armMatch && !f.armShape) {
            const Trajectory* t = tracker_.find(f.trajectoryId);
            f.onArmTrajectory = t->isArm();
            f.pathFrames = int16_t(t->path.size());
            const MotionFilter::Verdict v = motion_.judge(*t, arm, gripper_);
            f.pathDistance_m = float(v.distance_m);
            f.pathKept = v.kept;
            f.pathByGripper = v.byGripperPath;
        }
        f.label = labelWith(f, params_.motion.enabled);
    }
}

std::vector<TrackView> TeachingEngine::trackViews() const {
    std::vector<TrackView> views;
    const auto& c = setup_.calibration;
    auto project = [&](const Eigen::Vector3f& p) {
        return cv::Point2f(float(c.fx() * p.x() / p.z() + c.cxLeft()), float(c.fy() * p.y() / p.z() + c.cy()));
    };
    for (int64_t id : tracker_.lastAssignment()) {
        const Trajectory* t = id > 0 ? tracker_.find(id) : nullptr;
        if (!t) continue;
        TrackView v;
        v.id = t->id;
        v.pt = t->head.left.pt;
        v.head_m = t->head.position_m.cast<float>();
        v.length = t->length;
        size_t n = std::min<size_t>(t->path.size(), 12);
        for (size_t k = t->path.size() - n; k < t->path.size(); ++k) {
            v.trail.push_back(project(t->path[k].position_m));
            v.trail_m.push_back(t->path[k].position_m.cast<float>());
        }
        views.push_back(std::move(v));
    }
    return views;
}

}  // namespace heft
