#include "hw/sim/fig8_scenes.h"

#include "core/eval/scorer.h"
#include "core/recog/test_set.h"
#include "hw/sim/sim_session.h"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <random>

namespace heft::hw::sim {

namespace {

// The label mask of a rendered frame: 0 background, 1 arm and gripper, 2 + k the k-th object.
cv::Mat labelMask(const GroundTruth& truth, const std::vector<Surface>& surfaces,
                  const std::map<uint16_t, int>& objectOfSurface) {
    std::map<uint16_t, uint8_t> value;
    for (const auto& s : surfaces) {
        if (s.cls == SurfaceClass::Arm || s.cls == SurfaceClass::Gripper || s.cls == SurfaceClass::Marker) value[s.id] = 1;
        auto it = objectOfSurface.find(s.id);
        if (it != objectOfSurface.end()) value[s.id] = uint8_t(2 + it->second);
    }
    return eval::Scorer::labelMask(truth, surfaces, value);
}

std::map<int, db::LabelClass> labelClasses(const std::vector<Fig8Object>& objects) {
    std::map<int, db::LabelClass> c{{0, {"background", ""}}, {1, {"arm", ""}}};
    for (size_t k = 0; k < objects.size(); ++k) c[int(2 + k)] = {"object", objects[k].name};
    return c;
}

// The rendered frame as a labelled test image: objects[target] is what the rig holds.
db::TestImage labelledTestImage(SimRig& rig, const StereoFrame& frame, const std::vector<Fig8Object>& objects,
                                size_t target, std::string name, std::string source) {
    std::map<uint16_t, int> objectOf;
    for (const auto& s : *rig.surfaces())
        if (s.cls == SurfaceClass::HeldObject) objectOf[s.id] = int(target);
    db::TestImage img;
    img.name = std::move(name);
    img.source = std::move(source);
    img.left = frame.left, img.right = frame.right;
    const auto& c = rig.calibration();
    img.calibration = rectifiedCalibrationJson(c.fx(), c.fy(), c.cxLeft(), c.cy(), c.baseline_m());
    img.labels = labelMask(*rig.groundTruth(), *rig.surfaces(), objectOf);
    img.classes = labelClasses(objects);
    img.labelledBy = "simulator ground truth";
    return img;
}

}  // namespace

SimParams fig8ObjectParams(const hw::Settings& settings, const Fig8Object& t) {
    SimParams p = settings.sim;
    p.object = t.shape, p.object_index = t.index, p.distractor = false, p.marker = false;
    return p;
}

// A rig for one object at the teaching session's frame rate, its motion running.
std::unique_ptr<SimRig> fig8Rig(const hw::Settings& settings, const Fig8Object& t, bool nativeRate,
                                std::shared_ptr<const TextureSet> textures, int seed) {
    SimParams p = fig8ObjectParams(settings, t);
    p.seed = seed;
    if (!nativeRate) p.frame_rate_hz = frameRateForSnapshots(p, kSnapshotsPerPath, settings.snapshot.interval_frames);
    auto rig = makeSimRig(p, textures);
    rig->arm().execute(rig->defaultMotion());
    return rig;
}

// The manual baseline's snapshot: every stereo feature of the frame the ground truth puts on the
// held object, as a person outlining the object in that image would keep.
Snapshot fig8ManualSnapshot(const hw::Settings& settings, SimRig& rig, const Snapshot& auto_) {
    StereoFrame frame = rig.frameAt(auto_.time_s);
    StereoFeatureSet set = StereoFeatureExtractor(settings.sift, settings.stereo, rig.calibration()).process(frame.left, frame.right);
    Snapshot s;
    s.number = auto_.number, s.frame = auto_.frame, s.time_s = auto_.time_s, s.imageSize = frame.left.size();
    std::vector<int> keep;
    for (size_t i = 0; i < set.features.size(); ++i)
        if (eval::Scorer::classesAt(*rig.groundTruth(), *rig.surfaces(), {set.features[i].left.pt})[0] ==
            SurfaceClass::HeldObject)
            keep.push_back(int(i));
    s.descriptors.create(int(keep.size()), set.descriptors.cols, CV_32F);
    for (size_t k = 0; k < keep.size(); ++k) {
        SnapshotFeature f;
        f.feature = set.features[size_t(keep[k])];
        // No trajectories in a still image: each feature its own point (none shared between snapshots).
        f.trajectoryId = int64_t(auto_.number) * 100000 + int64_t(k);
        f.label = FeatureLabel::Object;
        s.features.push_back(f);
        set.descriptors.row(keep[k]).copyTo(s.descriptors.row(int(k)));
    }
    return s;
}

db::TestImage fig8TestScene(const hw::Settings& settings, const std::vector<Fig8Object>& objects, size_t target, int k,
                        double occlusion, bool nativeRate, std::shared_ptr<const TextureSet> textures) {
    std::mt19937 rng(unsigned(settings.sim.seed) * 7919u + unsigned(target) * 131u + unsigned(k));
    auto rig = fig8Rig(settings, objects[target], nativeRate, textures, settings.sim.seed * 1000 + int(target) * 9 + k + 17);
    double duration = rig->defaultMotion().waypoints_m.size() > 1
                          ? 4.0 * loadScene(rig->params()).pathSide / rig->params().arm_speed_mps
                          : 10.0;
    double t = std::uniform_real_distribution<double>(0.05 * duration, 0.95 * duration)(rng);
    rig->arm().advanceTo(t);
    Eigen::Vector3d g = rig->arm().truePosition();
    // Three unknown objects (clutter the database has never seen): one in front that covers part
    // of the target, two beside it.
    std::uniform_real_distribution<double> u(0, 1);
    auto side = [&] { return u(rng) < 0.5 ? -1.0 : 1.0; };
    std::vector<ClutterObject> clutter;
    // The box in front hides `occlusion` of the target's width in the image: placed in the left
    // camera's frame (x right, z forward) so that its near edge covers that much of the target.
    const auto& cam = rig->leftCamera();
    Eigen::Vector3d pt = cam.R_cw * g + cam.t_cw;
    double h = loadScene(rig->params()).cubeSize / 2;
    double zo = pt.z() - (0.09 + 0.04 * u(rng));
    double s = side(), edge = (pt.x() + s * h) / pt.z() - s * 2 * occlusion * h / pt.z();
    Eigen::Vector3d po(zo * edge + s * h, pt.y() + (-0.01 + 0.02 * u(rng)), zo);
    if (occlusion > 0) clutter.push_back({-1, cam.R_cw.transpose() * (po - cam.t_cw), 0.0});
    for (int c = 0; c < 2; ++c) {
        Eigen::Vector3d at = g + Eigen::Vector3d(side() * (0.10 + 0.06 * u(rng)), -0.02 + 0.10 * u(rng), -0.04 + 0.08 * u(rng));
        clutter.push_back({-1, at, -40 + 80 * u(rng)});
    }
    rig->addClutter(clutter);  // background to the labels
    StereoFrame frame = rig->frameAt(t);
    return labelledTestImage(*rig, frame, objects, target, objects[target].name + " scene " + std::to_string(k + 1),
                             rig->description() + " at t = " + std::to_string(t) + " s");
}

db::TestImage aspectTestScene(const hw::Settings& settings, const std::vector<Fig8Object>& objects, size_t target,
                              double yaw_deg, double pitch_deg, bool held, std::shared_ptr<const TextureSet> textures,
                              Eigen::Isometry3d& cameraFromObject) {
    const unsigned view = unsigned(std::lround(yaw_deg + 360)) * 1000u + unsigned(std::lround(pitch_deg + 90));
    std::mt19937 rng(unsigned(settings.sim.seed) * 7919u + unsigned(target) * 131u + view);
    SimParams p = fig8ObjectParams(settings, objects[target]);
    p.motion = "square";
    p.grasp_yaw_deg = p.grasp_pitch_deg = 0;  // the object's frame is the gripper's at this grasp
    p.seed = int(settings.sim.seed * 1000 + int(target) * 7 + int(view % 997) + 29);
    auto rig = makeSimRig(p, textures);
    if (!held) rig->hideArm();
    const double deg = M_PI / 180.0;
    Eigen::Quaterniond turn(Eigen::AngleAxisd(pitch_deg * deg, Eigen::Vector3d::UnitX()) *
                            Eigen::AngleAxisd(yaw_deg * deg, Eigen::Vector3d::UnitZ()));
    const Eigen::Vector3d g = loadScene(p).pathCentre;
    rig->arm().place(g, turn);
    // Two unknown boxes beside it, one to each side, never in front of it.
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<ClutterObject> clutter;
    for (double s : {-1.0, 1.0})
        clutter.push_back({-1, g + Eigen::Vector3d(s * (0.13 + 0.05 * u(rng)), 0.02 + 0.08 * u(rng), -0.05 + 0.1 * u(rng)),
                           -40 + 80 * u(rng)});
    rig->addClutter(clutter);
    StereoFrame frame = rig->frameAt(0.0);
    const auto& cam = rig->leftCamera();
    Eigen::Isometry3d worldFromObject = Eigen::Isometry3d::Identity();
    worldFromObject.linear() = rig->arm().trueOrientation().toRotationMatrix();
    worldFromObject.translation() = rig->arm().truePosition();
    cameraFromObject = heft::worldFromCamera(cam.R_cw, cam.t_cw).inverse() * worldFromObject;
    char name[96];
    std::snprintf(name, sizeof name, "%s yaw %.0f pitch %.0f", objects[target].name.c_str(), yaw_deg, pitch_deg);
    return labelledTestImage(*rig, frame, objects, target, name,
                             rig->description() + (held ? ", held, the wrist at yaw " : ", alone, turned to yaw ") +
                                 std::to_string(yaw_deg) + " deg, pitch " + std::to_string(pitch_deg) + " deg");
}

}  // namespace heft::hw::sim
