// Live sessions through the network rig: `heft sim-serve` (its own process) as the camera and the
// arm, with the faults of real devices; train-arm and teach command the motion through the
// driver, measure the camera-arm offset and pair frames with the arm; a stalled camera, a lost
// arm connection and a wrong or missing hand-eye file each stop or refuse the session cleanly.
#include "cli_runner.h"
#include "sim_serve_fixture.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

using namespace heft::test;
namespace fs = std::filesystem;

namespace {

// A shorter square keeps a fault's session near ten seconds; server and sessions agree on it. The
// teaching test runs the paper's square (the figures are for it).
const std::string kSide = "sim.path_side_m=0.25";
const std::vector<std::string> kFaults = {"--latency-ms", "80", "--jitter-ms", "10", "--drop", "0.05", "--clock-offset-s", "0.5"};
constexpr double kInjectedOffset_s = 0.58;  // latency + clock offset: what the stream's frames lag the arm by
// The estimate measures the real delay, which the renderer and the decoder lengthen when other
// tests share the two cores (by up to 40 ms seen); alone on the machine `heft experiment live`
// measures it within 5 ms (the 20 ms figure is that command's).
constexpr double kOffsetTolerance_s = 0.06;

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

double number(const std::string& text, const std::string& pattern) {
    std::smatch m;
    if (!std::regex_search(text, m, std::regex(pattern))) return -1;
    return std::stod(m[1]);
}

class LiveSession : public ::testing::Test {
protected:
    // One hand-eye calibration for the suite, on a rig serving the board.
    static void SetUpTestSuite() {
        SimServeProcess rig({"--set", "sim.object=board"});
        ASSERT_TRUE(rig.ready()) << rig.log();
        dir_ = scratch("live-session");
        handEye_ = dir_ / "hand_eye.yml";
        auto r = runHeft({"calibrate-hand-eye", "--arm", rig.arm, "--source", rig.camera, "--calib", rig.calib, "--centre",
                          "0,-0.35,0.33", "--poses", "8", "--settle-s", "0.6", "--out", handEye_.string()});
        ASSERT_EQ(r.exitCode, 0) << r.err;
    }
    static fs::path dir_, handEye_;

    // The options of a live session on `rig`; `shortPath`: the shorter square (the faults' tests).
    static std::vector<std::string> live(const SimServeProcess& rig, bool shortPath = true) {
        std::vector<std::string> o = {"--source", rig.camera, "--calib", rig.calib, "--arm", rig.arm, "--hand-eye", handEye_.string()};
        if (shortPath) o.insert(o.end(), {"--set", kSide});
        return o;
    }
};
fs::path LiveSession::dir_, LiveSession::handEye_;

}  // namespace

TEST_F(LiveSession, TrainsAndTeachesThroughTheNetworkRigWithItsFaults) {
    const fs::path db = dir_ / "live.db";
    fs::remove(db);
    {
        SimServeProcess rig(with({"--set", "sim.object=none"}, kFaults));
        ASSERT_TRUE(rig.ready()) << rig.log();
        auto r = runHeft(with({"train-arm", "--db", db.string()}, live(rig, false)));
        ASSERT_EQ(r.exitCode, 0) << r.err;
        double offset = number(r.err, "camera-arm offset ([0-9.]+) s");
        EXPECT_NEAR(offset, kInjectedOffset_s, kOffsetTolerance_s) << r.err;
        EXPECT_NE(r.out.find("arm features"), std::string::npos) << r.out;
    }
    SimServeProcess rig(kFaults);
    ASSERT_TRUE(rig.ready()) << rig.log();
    auto r = runHeft(with({"teach", "--object", "cube", "--db", db.string()}, live(rig, false)));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NEAR(number(r.err, "camera-arm offset ([0-9.]+) s"), kInjectedOffset_s, kOffsetTolerance_s) << r.err;
    // "N frames at F Hz (P processed, D dropped), S snapshots": at the camera's 15 Hz with the
    // region around the gripper, most frames are processed (the figure, 95%, is measured by
    // `heft experiment live`; here other tests share the cores, so the bound only guards the pacing).
    double frames = number(r.out, "taught 'cube': ([0-9]+) frames"), processed = number(r.out, "\\(([0-9]+) processed");
    EXPECT_GT(frames, 100) << r.out;
    EXPECT_GE(processed / frames, 0.8) << r.out;
    EXPECT_GE(number(r.out, "([0-9]+) snapshots"), 50) << r.out;
    auto check = runHeft({"db", "check", db.string()});
    EXPECT_EQ(check.exitCode, 0) << check.out << check.err;
    auto info = runHeft({"db", "info", db.string(), "--json", (dir_ / "info.json").string()});
    ASSERT_EQ(info.exitCode, 0) << info.err;
    auto j = readJson(dir_ / "info.json");
    EXPECT_EQ(j["incomplete_sessions"].get<int>(), 0);
    EXPECT_EQ(j["objects"].get<int>(), 1);
}

// --record: the frames a live session processed, with their arm states; teaching from the two
// recordings gives the same database as the live sessions did. The stored session names the
// rectified camera, the whole hand-eye transform and the measured offset.
TEST_F(LiveSession, RecordingWhileTeachingReplaysToTheSameDatabase) {
    const fs::path db = dir_ / "recorded-live.db", replayed = dir_ / "replayed.db";
    const fs::path armRec = dir_ / "rec-arm", cubeRec = dir_ / "rec-cube";
    for (const auto& p : {db, replayed, armRec, cubeRec}) fs::remove_all(p);
    {
        SimServeProcess rig(with({"--set", "sim.object=none"}, kFaults));
        ASSERT_TRUE(rig.ready()) << rig.log();
        auto r = runHeft(with({"train-arm", "--db", db.string(), "--record", armRec.string()}, live(rig)));
        ASSERT_EQ(r.exitCode, 0) << r.err;
        EXPECT_NE(r.out.find("recorded "), std::string::npos) << r.out;
    }
    std::string liveTaught;
    {
        SimServeProcess rig(kFaults);
        ASSERT_TRUE(rig.ready()) << rig.log();
        auto r = runHeft(with({"teach", "--object", "cube", "--db", db.string(), "--record", cubeRec.string()}, live(rig)));
        ASSERT_EQ(r.exitCode, 0) << r.err;
        liveTaught = r.out;
        // A folder that already holds a recording is refused before anything moves.
        auto again = runHeft(with({"teach", "--object", "cube2", "--db", db.string(), "--record", cubeRec.string()}, live(rig)));
        EXPECT_EQ(again.exitCode, 2);
        EXPECT_NE(again.err.find("already holds a recording"), std::string::npos) << again.err;
    }
    double processed = number(liveTaught, "\\(([0-9]+) processed"), recorded = number(liveTaught, "recorded ([0-9]+) processed frames");
    EXPECT_GT(processed, 30) << liveTaught;
    EXPECT_EQ(recorded, processed) << liveTaught;

    auto r = runHeft({"train-arm", "--db", replayed.string(), "--source", "recording:" + armRec.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = runHeft({"teach", "--object", "cube", "--db", replayed.string(), "--source", "recording:" + cubeRec.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(number(r.out, "([0-9]+) snapshots"), number(liveTaught, "([0-9]+) snapshots")) << r.out << liveTaught;
    EXPECT_EQ(number(r.out, "([0-9]+) object features"), number(liveTaught, "([0-9]+) object features")) << r.out << liveTaught;
    nlohmann::json info[2];
    for (int k = 0; k < 2; ++k) {
        const fs::path out = dir_ / ("record-info-" + std::to_string(k) + ".json");
        ASSERT_EQ(runHeft({"db", "info", (k ? replayed : db).string(), "--json", out.string()}).exitCode, 0);
        info[k] = readJson(out);
    }
    for (const char* key : {"snapshots", "features", "object_features", "arm_features", "per_object"})
        EXPECT_EQ(info[0][key], info[1][key]) << key;

    // The live session as stored: the camera's rectified geometry, the hand-eye transform, the offset.
    ASSERT_EQ(runHeft({"db", "export", db.string(), "--json", (dir_ / "export.json").string()}).exitCode, 0);
    std::ifstream in(dir_ / "export.json");
    const std::string exported((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const char* part : {"rectified 640x480", "base_from_camera [", "camera-arm offset 0."})
        EXPECT_NE(exported.find(part), std::string::npos) << part;
}

TEST_F(LiveSession, ACameraThatStallsStopsTheArmAndKeepsTheSession) {
    const fs::path db = dir_ / "stall.db";
    fs::remove(db);
    SimServeProcess rig({"--set", "sim.object=none", "--set", kSide, "--stall-after-s", "8"});
    ASSERT_TRUE(rig.ready()) << rig.log();
    auto r = runHeft(with({"train-arm", "--db", db.string()}, live(rig)));
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find("stalled"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(rig.camera.substr(std::string("stream:").size())), std::string::npos) << "names the camera:\n" << r.err;
    EXPECT_NE(r.err.find("the session is marked incomplete"), std::string::npos) << r.err;
    EXPECT_NE(rig.log().find("arm stopped"), std::string::npos) << rig.log();
    auto info = runHeft({"db", "info", db.string(), "--json", (dir_ / "stall.json").string()});
    ASSERT_EQ(info.exitCode, 0) << info.err;
    EXPECT_EQ(readJson(dir_ / "stall.json")["incomplete_sessions"].get<int>(), 1);
}

TEST_F(LiveSession, ALostArmConnectionStopsTheSessionAndLosesNothingStored) {
    const fs::path db = dir_ / "drop.db";
    fs::remove(db);
    SimServeProcess rig({"--set", "sim.object=none", "--set", kSide, "--arm-drop-after-s", "9"});
    ASSERT_TRUE(rig.ready()) << rig.log();
    auto r = runHeft(with({"train-arm", "--db", db.string()}, live(rig)));
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find("jsonl arm"), std::string::npos) << "names the arm:\n" << r.err;
    EXPECT_NE(rig.log().find("connections dropped"), std::string::npos) << rig.log();
    auto check = runHeft({"db", "check", db.string()});
    EXPECT_EQ(check.exitCode, 0) << check.out << check.err;
    auto info = runHeft({"db", "info", db.string(), "--json", (dir_ / "drop.json").string()});
    ASSERT_EQ(info.exitCode, 0) << info.err;
    auto j = readJson(dir_ / "drop.json");
    EXPECT_EQ(j["incomplete_sessions"].get<int>(), 1);
    EXPECT_GT(j["snapshots"].get<int>(), 0) << "the snapshots taken before the drop are kept";
}

TEST_F(LiveSession, AHandEyeFileIsRequiredAndMustBeForThisCamera) {
    SimServeProcess rig({"--set", "sim.object=none"});
    ASSERT_TRUE(rig.ready()) << rig.log();
    const fs::path db = dir_ / "refused.db";
    fs::remove(db);
    auto r = runHeft({"train-arm", "--db", db.string(), "--source", rig.camera, "--calib", rig.calib, "--arm", rig.arm});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("heft calibrate-hand-eye"), std::string::npos) << "names the command that makes one:\n" << r.err;
    r = runHeft({"train-arm", "--db", db.string(), "--source", rig.camera, "--calib", rig.calib});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("--arm"), std::string::npos) << r.err;
    // The same file with another camera's focal length.
    std::ifstream in(handEye_);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text = std::regex_replace(text, std::regex("\nfx: [0-9.e+]+"), "\nfx: 812.5");
    const fs::path other = dir_ / "other_camera.yml";
    std::ofstream(other) << text;
    r = runHeft({"train-arm", "--db", db.string(), "--source", rig.camera, "--calib", rig.calib, "--arm", rig.arm, "--hand-eye",
                 other.string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("another camera"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(db)) << "refused before the database is touched";
    EXPECT_EQ(rig.log().find("move through"), std::string::npos) << "nothing moved:\n" << rig.log();
}

// `heft experiment live`, small: its own sim-serve processes, the hand-eye against truth, the square
// taught live and in-process on the same seed, compared.
TEST(LiveExperiment, TheLiveSessionMatchesTheInProcessOne) {
    const fs::path dir = scratch("live-experiment");
    auto r = runHeft({"experiment", "live", "--motions", "square", "--poses", "8", "--placements", "2", "--set", kSide, "--out", (dir / "work").string(),
                      "--json", (dir / "live.json").string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(dir / "live.json");
    EXPECT_LT(j["hand_eye"]["truth_error_mm"].get<double>(), 2.0) << j.dump(1);
    EXPECT_LT(j["hand_eye"]["truth_error_deg"].get<double>(), 0.3) << j.dump(1);
    ASSERT_EQ(j["sessions"].size(), 1u);
    const auto& s = j["sessions"][0];
    EXPECT_EQ(s["motion"], "square");
    EXPECT_NEAR(s["object_precision"].get<double>(), s["object_precision_in_process"].get<double>(), 0.05) << s.dump(1);
    EXPECT_GE(s["snapshots"].get<double>(), 0.85 * s["snapshots_in_process"].get<double>()) << s.dump(1);
    EXPECT_NEAR(s["estimated_offset_s"].get<double>(), s["injected_offset_s"].get<double>(), kOffsetTolerance_s) << s.dump(1);
    EXPECT_NEAR(s["injected_offset_s"].get<double>(), kInjectedOffset_s, 1e-9);
    EXPECT_EQ(s["processed"].get<int>() + s["dropped"].get<int>(), s["frames"].get<int>());
    // The pick check runs and reports each placement (its figures are the full command's).
    const auto& pick = j["pick"];
    EXPECT_EQ(pick["placements"].get<int>(), 2);
    EXPECT_EQ(pick["per_placement"].size(), 2u);
    EXPECT_LE(pick["within_1cm"].get<int>(), pick["recognised"].get<int>());
}
