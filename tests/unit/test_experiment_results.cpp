// The experiments' typed results (hw/experiments): a saved aspects result reads back into the
// result it was written from, key for key, and a file that is not one is refused by name.
#include "core/error.h"
#include "hw/experiments/aspects_experiment.h"
#include "hw/experiments/paper_tables_experiment.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace heft::hw::experiments {
namespace {

AspectsResult twoMotions() {
    AspectsResult r;
    r.options.objects = 1, r.options.yawStep_deg = 180, r.options.pitches_deg = {0, 30};
    r.options.grasps = {{0, 0}, {90, 0}, {0, 90}};
    r.seed = 5, r.stereoMode = "improved", r.textures = "procedural", r.turnIntervalFrames = 3;
    for (const char* motion : {"square", "all-aspect"}) {
        AspectsMotion m;
        m.motion = motion;
        AspectsView seen;
        seen.motion = motion, seen.object = "cube 0", seen.yaw_deg = 0, seen.detected = 0.75, seen.objectFeatures = 40;
        seen.poseError_mm = 2.5, seen.poseError_deg = 0.4, seen.inliers = 12, seen.falseInliers = 1;
        AspectsView bare = seen;  // a face that shows no features: no fraction, no pose
        bare.yaw_deg = 180, bare.detected.reset(), bare.objectFeatures = 0, bare.poseError_mm.reset(),
        bare.poseError_deg.reset(), bare.inliers.reset();
        m.views = {seen, bare};
        AspectsObjectSummary s;
        s.motion = motion, s.object = "cube 0", s.minDetectedAtPitch0 = 0.75, s.snapshots = 18, s.grasps = 1, s.posedViews = 1;
        s.medianPoseError_mm = 2.5;
        m.objects = {s};
        m.detected = 0.7, m.falseRate = 0.002, m.maxFalsePerView = 0.01;
        r.motions.push_back(m);
    }
    r.testset = "/tmp/x/aspects-testset.heftdb";
    r.databases = {{"square", "/tmp/x/aspects-square.heftdb"}, {"all-aspect", "/tmp/x/aspects-all-aspect.heftdb"}};
    return r;
}

TEST(ExperimentResults, AnAspectsResultReadsBackKeyForKey) {
    const nlohmann::json written = toJson(twoMotions());
    const AspectsResult read = aspectsFromJson(written, "aspects.json");
    EXPECT_EQ(toJson(read), written);
    ASSERT_EQ(read.motions.size(), 2u);
    EXPECT_EQ(read.motions[1].motion, "all-aspect");
    EXPECT_FALSE(read.motions[0].views[1].detected);
    EXPECT_EQ(read.motions[0].views[0].inliers, 12);
    EXPECT_EQ(read.options.motions, (std::vector<std::string>{"square", "all-aspect"}));
}

TEST(ExperimentResults, WhatIsNotAnAspectsResultIsRefusedByName) {
    EXPECT_THROW(aspectsFromJson(nlohmann::json{{"rows", nlohmann::json::array()}}, "table1.json"), Error);
    nlohmann::json broken = toJson(twoMotions());
    broken["rows"][1].erase("false");
    try {
        aspectsFromJson(broken, "old.json");
        FAIL() << "a row without its false fraction was read";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("old.json: rows[1]: no \"false\""), std::string::npos) << e.what();
    }
    broken = toJson(twoMotions());
    broken["summary"][0]["snapshots"] = "many";
    EXPECT_THROW(aspectsFromJson(broken, "old.json"), Error);
}

TEST(ExperimentResults, OptionsAreCheckedBeforeAnythingRuns) {
    PaperTableOptions table;
    table.table = "table3", table.objects = 1;
    EXPECT_THROW(table.validate(), Error);  // table3 compares objects with each other
    AspectsOptions aspects;
    aspects.pitches_deg = {80};
    EXPECT_THROW(aspects.validate(), Error);  // beyond the arm's tilt
    aspects.pitches_deg = {0}, aspects.motions = {"spin"};
    EXPECT_THROW(aspects.validate(), Error);
}

}  // namespace
}  // namespace heft::hw::experiments
