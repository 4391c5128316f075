// record, replay and the real-data sources end to end: a simulated session recorded and replayed
// gives exactly the live session's snapshots and labels; the EuRoC excerpt is tracked; broken
// recordings are refused with the file named.
#include "cli_runner.h"
#include "core/db/object_database.h"
#include "core/recog/object_model.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <fstream>

using namespace heft::test;
namespace fs = std::filesystem;
using heft::db::ObjectDatabase;

namespace {

constexpr const char* kFrames = "25";    // a recording of 25 frames holds 4 snapshots of 5 frames
constexpr const char* kSnapshots = "4";

void expectSameSnapshots(const std::vector<heft::Snapshot>& a, const std::vector<heft::Snapshot>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (size_t s = 0; s < a.size(); ++s) {
        EXPECT_EQ(a[s].frame, b[s].frame);
        ASSERT_EQ(a[s].features.size(), b[s].features.size()) << "snapshot " << s;
        for (size_t i = 0; i < a[s].features.size(); ++i) {
            const auto &fa = a[s].features[i], &fb = b[s].features[i];
            EXPECT_EQ(fa.label, fb.label) << "snapshot " << s << " feature " << i;
            EXPECT_EQ(fa.trajectoryId, fb.trajectoryId);
            EXPECT_EQ(fa.feature.left.pt, fb.feature.left.pt);
            EXPECT_FLOAT_EQ(float(fa.feature.position_m.z()), float(fb.feature.position_m.z()));
        }
    }
}

std::vector<heft::Snapshot> objectSnapshots(const fs::path& db, const std::string& name) {
    ObjectDatabase d(db.string(), ObjectDatabase::Access::ReadOnly);
    auto o = d.taughtObject(name);
    EXPECT_TRUE(o.has_value()) << db;
    return o ? o->snapshots : std::vector<heft::Snapshot>{};
}

void expectSameArm(const fs::path& a, const fs::path& b) {
    ObjectDatabase da(a.string(), ObjectDatabase::Access::ReadOnly), db(b.string(), ObjectDatabase::Access::ReadOnly);
    auto fa = da.armFeatures(), fb = db.armFeatures();
    ASSERT_TRUE(fa && fb);
    ASSERT_EQ(fa->descriptors.rows, fb->descriptors.rows);
    EXPECT_EQ(cv::norm(fa->descriptors, fb->descriptors, cv::NORM_INF), 0.0);
    EXPECT_EQ(fa->groups, fb->groups);
}

}  // namespace

TEST(CliRecord, SimulatedSessionReplaysExactly) {
    fs::path dir = scratch("record-replay");
    fs::path armRec = dir / "arm", cubeRec = dir / "cube";
    auto r = runHeft({"record", "--source", "sim", "--arm-training", "--out", armRec.string(), "--frames", kFrames});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("recorded 25 frames"), std::string::npos) << r.out;
    r = runHeft({"record", "--source", "sim", "--out", cubeRec.string(), "--frames", kFrames});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    // The recording refuses to be overwritten.
    r = runHeft({"record", "--source", "sim", "--out", cubeRec.string(), "--frames", "1"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("already holds a recording"), std::string::npos) << r.err;

    fs::path live = dir / "live.heftdb", replay1 = dir / "replay1.heftdb", replay2 = dir / "replay2.heftdb";
    ASSERT_EQ(runHeft({"train-arm", "--source", "sim", "--db", live.string(), "--snapshots", kSnapshots}).exitCode, 0);
    for (const auto& db : {replay1, replay2}) {
        r = runHeft({"train-arm", "--source", "recording:" + armRec.string(), "--db", db.string(), "--snapshots", kSnapshots});
        ASSERT_EQ(r.exitCode, 0) << r.err;
    }
    expectSameArm(live, replay1);
    expectSameArm(replay1, replay2);

    r = runHeft({"teach", "--source", "sim", "--object", "cube", "--db", live.string(), "--snapshots", kSnapshots});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    for (const auto& db : {replay1, replay2}) {
        r = runHeft({"teach", "--source", "recording:" + cubeRec.string(), "--object", "cube", "--db", db.string(),
                     "--snapshots", kSnapshots});
        ASSERT_EQ(r.exitCode, 0) << r.err;
        // The recording carries the simulator's ground truth, so the replay is scored too.
        EXPECT_NE(r.out.find("against the simulator's ground truth"), std::string::npos) << r.out;
    }
    auto liveSnaps = objectSnapshots(live, "cube");
    ASSERT_EQ(liveSnaps.size(), 4u);
    size_t object = 0;
    for (const auto& s : liveSnaps) object += s.count(heft::FeatureLabel::Object);
    EXPECT_GT(object, 20u);
    expectSameSnapshots(liveSnaps, objectSnapshots(replay1, "cube"));
    expectSameSnapshots(objectSnapshots(replay1, "cube"), objectSnapshots(replay2, "cube"));
}

// Issue 22: a session whose wrist turns (the all-aspect motion's first square) replays to the same
// snapshots, the same gripper poses and so the same object model.
TEST(CliRecord, AnAllAspectSessionReplaysToTheSameModel) {
    fs::path dir = scratch("record-all-aspect");
    fs::path armRec = dir / "arm", cubeRec = dir / "cube";
    const std::vector<std::string> motion{"--motion", "all-aspect"};
    auto with = [&](std::vector<std::string> a) {
        a.insert(a.end(), motion.begin(), motion.end());
        return a;
    };
    auto r = runHeft({"record", "--source", "sim", "--arm-training", "--out", armRec.string(), "--frames", kFrames,
                      "--set", "sim.motion=all-aspect"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = runHeft({"record", "--source", "sim", "--out", cubeRec.string(), "--frames", kFrames, "--set", "sim.motion=all-aspect"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    fs::path live = dir / "live.heftdb", replay = dir / "replay.heftdb";
    ASSERT_EQ(runHeft(with({"train-arm", "--source", "sim", "--db", live.string(), "--snapshots", kSnapshots})).exitCode, 0);
    ASSERT_EQ(runHeft({"train-arm", "--source", "recording:" + armRec.string(), "--db", replay.string(), "--snapshots", kSnapshots}).exitCode, 0);
    r = runHeft(with({"teach", "--source", "sim", "--object", "cube", "--db", live.string(), "--snapshots", kSnapshots}));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = runHeft({"teach", "--source", "recording:" + cubeRec.string(), "--object", "cube", "--db", replay.string(),
                 "--snapshots", kSnapshots});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto a = objectSnapshots(live, "cube"), b = objectSnapshots(replay, "cube");
    ASSERT_EQ(a.size(), 4u);
    expectSameSnapshots(a, b);
    // The wrist turns all along: a snapshot every snapshot.turn_interval_frames (3), not every 5,
    // in the replay too (the recorded arm states carry the turn).
    for (size_t s = 1; s < a.size(); ++s) EXPECT_EQ(a[s].frame - a[s - 1].frame, 3) << s;
    for (size_t s = 1; s < b.size(); ++s) EXPECT_EQ(b[s].frame - b[s - 1].frame, 3) << s;
    // The wrist turned between the first and the last snapshot, and both runs recorded it.
    ASSERT_TRUE(a.front().cameraFromGripper && a.back().cameraFromGripper);
    double turned = Eigen::AngleAxisd(a.front().cameraFromGripper->linear().transpose() * a.back().cameraFromGripper->linear()).angle();
    EXPECT_GT(turned * 180 / M_PI, 20.0);
    for (size_t s = 0; s < a.size(); ++s) {
        ASSERT_TRUE(b[s].cameraFromGripper) << s;
        EXPECT_LT((a[s].cameraFromGripper->matrix() - b[s].cameraFromGripper->matrix()).norm(), 1e-9) << s;
    }
    // The same model: every object feature at the same place in the object's frame.
    ObjectDatabase da(live.string(), ObjectDatabase::Access::ReadOnly), db(replay.string(), ObjectDatabase::Access::ReadOnly);
    auto ma = da.objectFeatures(), mb = db.objectFeatures();
    heft::placeInObjectFrame(ma, heft::ObjectModelParams(heft::RecognitionParams{})), heft::placeInObjectFrame(mb, heft::ObjectModelParams(heft::RecognitionParams{}));
    ASSERT_EQ(ma.positions_m.size(), mb.positions_m.size());
    ASSERT_GT(ma.positions_m.size(), 20u);
    for (size_t i = 0; i < ma.positions_m.size(); ++i) EXPECT_LT((ma.positions_m[i] - mb.positions_m[i]).norm(), 1e-6f) << i;
}

TEST(CliRecord, BrokenRecordingsAreRefused) {
    fs::path dir = scratch("record-broken");
    fs::path rec = dir / "rec";
    ASSERT_EQ(runHeft({"record", "--source", "sim", "--arm-training", "--out", rec.string(), "--frames", "3"}).exitCode, 0);
    fs::path json = dir / "t.json";
    // A missing frame: the file is named.
    fs::copy(rec, dir / "missing", fs::copy_options::recursive);
    fs::remove(dir / "missing" / "left" / "000001.png");
    auto r = runHeft({"track-eval", "--source", "recording:" + (dir / "missing").string(), "--json", json.string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("000001.png"), std::string::npos) << r.err;
    // A corrupt PNG.
    fs::copy(rec, dir / "corrupt", fs::copy_options::recursive);
    {
        std::ofstream f(dir / "corrupt" / "right" / "000002.png", std::ios::binary | std::ios::trunc);
        f << "\x89PNG\r\n\x1a\n garbage";
    }
    r = runHeft({"track-eval", "--source", "recording:" + (dir / "corrupt").string(), "--json", json.string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("000002.png"), std::string::npos) << r.err;
    // A frames.csv with garbage: the line is named.
    fs::copy(rec, dir / "csv", fs::copy_options::recursive);
    {
        std::ofstream f(dir / "csv" / "frames.csv", std::ios::app);
        f << "seven,o'clock\n";
    }
    r = runHeft({"teach", "--source", "recording:" + (dir / "csv").string(), "--object", "x", "--db",
                 (dir / "x.heftdb").string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("frames.csv:5"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "x.heftdb")) << "a bad recording must fail before the database is created";
    // Sources that cannot teach, and unknown ones.
    r = runHeft({"teach", "--source", "euroc:/nowhere", "--object", "x", "--db", (dir / "y.heftdb").string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("recording:DIR"), std::string::npos) << r.err;
    r = runHeft({"track-eval", "--source", "webcam", "--json", json.string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("euroc:DIR"), std::string::npos) << r.err;
    r = runHeft({"track-eval", "--source", "uvc:/dev/video97", "--calib", (rec / "calib.yml").string(), "--json",
                 json.string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("/dev/video97"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("video devices"), std::string::npos) << r.err;
}

TEST(CliRecord, EurocExcerptIsTrackedForManyFrames) {
    HEFT_SKIP_WITHOUT("stereo/euroc-micro/mav0");
    fs::path dir = scratch("track-euroc");
    fs::path json = dir / "track.json";
    auto r = runHeft({"track-eval", "--source", "euroc:" + shared("stereo/euroc-micro").string(), "--json", json.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto doc = readJson(json);
    EXPECT_EQ(doc["frames"], 40);
    EXPECT_GT(doc["features_per_frame"].get<double>(), 200.0);
    EXPECT_GT(doc["trajectories"].get<int>(), 300);
    // Real images, a moving camera: the median feature is kept for a good part of the 2 s.
    EXPECT_GE(doc["median_trajectory_length"].get<double>(), 10.0);
    EXPECT_GE(doc["longest_trajectory"].get<int>(), 35);
    // Recording a real source keeps its frames rectified, with the rectified calibration.
    fs::path rec = dir / "rec";
    r = runHeft({"record", "--source", "euroc:" + shared("stereo/euroc-micro").string(), "--out", rec.string(),
                 "--frames", "5"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    fs::path json2 = dir / "track2.json";
    r = runHeft({"track-eval", "--source", "recording:" + rec.string(), "--json", json2.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto doc2 = readJson(json2);
    EXPECT_EQ(doc2["frames"], 5);
    EXPECT_EQ(doc2["per_frame"][0]["stereo_features"], doc["per_frame"][0]["stereo_features"]);
}

TEST(CliRecord, MiddleburyAndFolderSources) {
    HEFT_SKIP_WITHOUT("stereo/middlebury-motorcycle/im0.png");
    fs::path dir = scratch("sources");
    fs::path json = dir / "m.json";
    auto r = runHeft({"track-eval", "--source", "middlebury:" + shared("stereo/middlebury-motorcycle").string(),
                      "--json", json.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(readJson(json)["frames"], 1);
    EXPECT_GT(readJson(json)["features_per_frame"].get<double>(), 300.0);
    // A plain folder: left/ right/ and a calibration given on the command line.
    fs::create_directories(dir / "pairs" / "left");
    fs::create_directories(dir / "pairs" / "right");
    fs::copy_file(shared("stereo/middlebury-motorcycle/im0.png"), dir / "pairs" / "left" / "a.png");
    fs::copy_file(shared("stereo/middlebury-motorcycle/im1.png"), dir / "pairs" / "right" / "a.png");
    r = runHeft({"track-eval", "--source", "folder:" + (dir / "pairs").string(), "--json", json.string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("--calib"), std::string::npos) << r.err;
    r = runHeft({"track-eval", "--source", "folder:" + (dir / "pairs").string(), "--calib",
                 shared("stereo/middlebury-motorcycle/calib.txt").string(), "--json", json.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_GT(readJson(json)["features_per_frame"].get<double>(), 300.0);
}
