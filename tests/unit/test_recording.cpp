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
