#include "core/error.h"
#include "hw/recording.h"
#include "hw/sim/sim_rig.h"
#include "test_support.h"

#include <opencv2/imgcodecs.hpp>

using namespace heft;
using namespace heft::hw;

namespace {
std::filesystem::path recordSim(int frames) {
    auto dir = test::scratchDir("rec") / "session";
    auto rig = sim::makeSimRig({});
    rig->arm().execute(rig->defaultMotion());
    RecordingMeta meta;
    meta.description = rig->description();
    meta.R_cw = rig->leftCamera().R_cw;
    meta.t_cw = rig->leftCamera().t_cw;
    RecordingWriter w(dir.string(), rig->calibration(), meta, rig->surfaces());
    for (int i = 0; i < frames; ++i) w.write(*rig->next(), rig->groundTruth());
    return dir;
}
}  // namespace

TEST(Recording, ReplaysWhatWasRecorded) {
    auto dir = recordSim(3);
    auto rig = sim::makeSimRig({});
    rig->arm().execute(rig->defaultMotion());
    RecordingSource rec(dir.string());
    EXPECT_EQ(rec.frameCount(), 3u);
    EXPECT_TRUE(rec.hasGroundTruth());
    EXPECT_NEAR((rec.meta().R_cw - rig->leftCamera().R_cw).norm(), 0, 1e-9);
    for (int i = 0; i < 3; ++i) {
        auto live = rig->next();
        auto replay = rec.next();
        ASSERT_TRUE(replay);
        EXPECT_EQ(replay->index, live->index);
        EXPECT_NEAR(replay->time_s, live->time_s, 1e-6);
        EXPECT_EQ(cv::norm(replay->left, live->left, cv::NORM_INF), 0);  // PNG is lossless
        EXPECT_NEAR((replay->arm->position_m - live->arm->position_m).norm(), 0, 1e-6);
    }
    EXPECT_FALSE(rec.next());
    EXPECT_THROW(RecordingWriter(dir.string(), rig->calibration(), {}, nullptr), Error);  // refuses to overwrite
}

TEST(Recording, MissingFramesAndBrokenIndexAreNamed) {
    auto dir = recordSim(3);
    std::filesystem::remove(dir / "right" / "000001.png");
    RecordingSource rec(dir.string());
    EXPECT_TRUE(rec.next());
    try {
        rec.next();
        FAIL() << "a missing frame went unnoticed";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("right/000001.png"), std::string::npos) << e.what();
    }
    test::writeText(dir / "frames.csv", "index,time_s\n0,0.0\nbroken\n");
    try {
        RecordingSource broken(dir.string());
        FAIL() << "a malformed frames.csv was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("frames.csv:3"), std::string::npos) << e.what();
    }
    EXPECT_THROW(RecordingSource((dir / "nope").string()), Error);
}

TEST(Recording, ValuesAreCheckedWhereTheyEnter) {
    auto dir = recordSim(2);
    const std::string meta = [&] {
        std::ifstream in(dir / "meta.yml");
        return std::string((std::istreambuf_iterator<char>(in)), {});
    }();
    auto refusal = [&](const std::string& frames, const std::string& metaText) {
        test::writeText(dir / "frames.csv", frames);
        test::writeText(dir / "meta.yml", metaText);
        try {
            RecordingSource r(dir.string());
            while (r.next()) {
            }
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    const std::string good = "index,time_s\n0,0.0\n1,0.0667\n";
    EXPECT_EQ(refusal(good, meta), "");
    struct Case {
        std::string frames, meta, expect;
    } cases[] = {
        {"index,time_s\n0,inf\n1,0.1\n", meta, "frames.csv:2 time_s: 'inf' is not a finite number"},
        {"index,time_s\n0,nan\n", meta, "not a finite number"},
        {"index,time_s\n0,0.1\n1,0.05\n", meta, "does not increase"},
        {"index,time_s\n0,0.1abc\n", meta, "'0.1abc'"},
        {"index,time_s\n-4,0.1\n", meta, "is not a frame number"},
        {"index,time_s,x,y,z,qw,qx,qy,qz,moving\n0,0.1,0,0,0.3,2,0,0,0,0\n", meta, "not a unit quaternion"},
        {good, "%YAML:1.0\nframe_rate_hz: abc\n", "frame_rate_hz is not a number"},
        {good, "%YAML:1.0\nframe_rate_hz: 1e9\n", "outside 0.1 to 1000 Hz"},
        {good, "%YAML:1.0\nframe_rate_hz: 1e-9\n", "outside 0.1 to 1000 Hz"},
        {good, "%YAML:1.0\nframe_rate_hz: [1, 2\n", "meta.yml"},
        {good, "%YAML:1.0\nR_cw: [2, 0, 0, 0, 1, 0, 0, 0, 1]\n", "R_cw is not a rotation"},
    };
    for (const auto& c : cases) {
        std::string why = refusal(c.frames, c.meta);
        EXPECT_NE(why.find(c.expect), std::string::npos) << "expected '" << c.expect << "', got '" << why << "'";
    }
}

TEST(Recording, GroundTruthOfAnotherSizeIsRefused) {
    auto dir = recordSim(1);
    cv::Mat small(10, 10, CV_16UC1, cv::Scalar(0));
    cv::imwrite((dir / "gt/labels/000000.png").string(), small);
    cv::imwrite((dir / "gt/depth/000000.png").string(), small);
    RecordingSource r(dir.string());
    try {
        r.next();
        FAIL() << "ground truth of another size accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("not the size of its images"), std::string::npos) << e.what();
    }
}
