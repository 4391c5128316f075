#include "core/error.h"
#include "hw/settings.h"

#include <gtest/gtest.h>

using heft::Error;

TEST(Params, DefaultsAreThePapersValues) {
    heft::hw::Settings s;
    EXPECT_EQ(s.stereo.mode, "paper");
    EXPECT_DOUBLE_EQ(s.stereo.orientation_threshold_deg, 13.0);
    EXPECT_DOUBLE_EQ(s.stereo.descriptor_threshold, 300.0);
    EXPECT_DOUBLE_EQ(s.sim.baseline_m, 0.12);
    EXPECT_EQ(s.sim.width, 640);
    EXPECT_DOUBLE_EQ(s.sim.frame_rate_hz, 15.0);
    EXPECT_EQ(s.registry().get("stereo.descriptor_threshold"), "300");
}

TEST(Params, SetByNameReachesTheStruct) {
    heft::hw::Settings s;
    s.registry().setAssignment("stereo.descriptor_threshold=250");
    s.registry().set("sim.distractor", "true");
    s.registry().set("sim.object", "can");
    EXPECT_DOUBLE_EQ(s.stereo.descriptor_threshold, 250.0);
    EXPECT_TRUE(s.sim.distractor);
    EXPECT_EQ(s.sim.object, "can");
}

TEST(Params, EveryParameterHasUnitSlotAndDescription) {
    heft::hw::Settings s;
    ASSERT_GT(s.registry().list().size(), 20u);
    for (const auto& p : s.registry().list()) {
        EXPECT_FALSE(p.description.empty()) << p.name;
        EXPECT_NE(p.name.find('.'), std::string::npos) << p.name;
        EXPECT_EQ(s.registry().get(p.name), p.defaultValue) << p.name;
    }
}

TEST(Params, BadValuesAreRefusedWithTheirName) {
    heft::hw::Settings s;
    try {
        s.registry().set("stereo.descriptor_threshold", "abc");
        FAIL() << "accepted a non-number";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("stereo.descriptor_threshold"), std::string::npos);
    }
    EXPECT_THROW(s.registry().set("stereo.no_such_thing", "1"), Error);
    EXPECT_THROW(s.registry().set("sim.width", "6.5"), Error);
    EXPECT_THROW(s.registry().set("sim.marker", "perhaps"), Error);
    EXPECT_THROW(s.registry().setAssignment("novalue"), Error);
    EXPECT_DOUBLE_EQ(s.stereo.descriptor_threshold, 300.0);  // unchanged by the failures
}

TEST(Params, ValuesOutsideTheirLimitsOrChoicesAreRefusedAndTheOldValueKept) {
    heft::hw::Settings s;
    auto refused = [&](const std::string& name, const std::string& value, const std::string& says) {
        std::string before = s.registry().get(name);
        try {
            s.registry().set(name, value);
            ADD_FAILURE() << name << "=" << value << " accepted";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
        }
        EXPECT_EQ(s.registry().get(name), before) << name;
    };
    refused("recog.size_check", "bogus", "one of candidates, match, off");
    refused("sim.object", "banana", "one of cube, can, none");
    refused("sim.width", "-5", "in [64, 4096]");
    refused("refine.ratio", "5", "in (0, 1]");
    refused("recog.ratio", "0", "in (0, 1]");
    refused("snapshot.interval_frames", "0", "in [1, 100000]");
    refused("sift.max_image_side", "10", "0 or in [64, 16384]");
    s.registry().set("sift.max_image_side", "0");  // 0: off, allowed outside the range
    EXPECT_EQ(s.sift.max_image_side, 0);
    // A rule between two parameters of a group: the change that breaks it is refused and undone.
    refused("stereo.min_disparity_px", "300", "stereo.max_disparity_px must exceed");
    refused("driver.acceleration_mps2", "0.9", "driver.acceleration_mps2 must be at most");
}

TEST(Params, AssignmentsTogetherAreCheckedAfterAllOfThemAndAppliedAllOrNothing) {
    heft::hw::Settings s;
    // In this order the first alone would break max > min; together they are valid.
    s.registry().setAssignments({"stereo.min_disparity_px=300", "stereo.max_disparity_px=400"});
    EXPECT_DOUBLE_EQ(s.stereo.min_disparity_px, 300);
    EXPECT_DOUBLE_EQ(s.stereo.max_disparity_px, 400);
    EXPECT_THROW(s.registry().setAssignments({"sim.width=320", "recog.size_check=bogus"}), Error);
    EXPECT_EQ(s.sim.width, 640);  // nothing of a refused batch is kept
    EXPECT_THROW(s.registry().setAssignments({"sim.width=320", "sim.width=400", "sim.object=banana"}), Error);
    EXPECT_EQ(s.sim.width, 640);  // a name given twice ends as it began
}

TEST(Params, ValidateAllSeesValuesChangedBehindTheRegistrysBack) {
    heft::hw::Settings s;
    EXPECT_NO_THROW(s.validate());
    s.recog.size_check = "bogus";
    EXPECT_THROW(s.validate(), Error);
    s.recog.size_check = "match";
    s.driver.workspace_min_x_m = 1.0;  // above its maximum
    EXPECT_THROW(s.validate(), Error);
}

TEST(Params, EveryDefaultLiesInsideItsOwnLimits) {
    heft::hw::Settings s;
    for (const auto& p : s.registry().list()) {
        if (p.type == "real" || p.type == "integer") {
            EXPECT_TRUE(p.limits.allows(std::stod(p.defaultValue))) << p.name;
        }
        if (p.type == "text") {
            EXPECT_TRUE(p.limits.allows(p.defaultValue)) << p.name;
        }
    }
}

TEST(Params, ValuesRoundTripThroughJsonExactly) {
    heft::hw::Settings a, b;
    a.registry().setAssignments({"motion.path_threshold_m=0.0096000000000000001", "sim.seed=7", "stereo.mode=improved",
                                 "tracker.position_tolerance_m=0.123456789012345"});
    b.registry().setFromJson(a.json(), "a's parameters");
    EXPECT_EQ(b.json(), a.json());
    EXPECT_DOUBLE_EQ(b.tracker.position_tolerance_m, 0.123456789012345);
    EXPECT_EQ(b.stereo.mode, "improved");
    // A bad file changes nothing and names itself and the parameter.
    try {
        b.registry().setFromJson(R"({"sim.seed": "3", "recog.size_check": "bogus"})", "old.json");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("old.json"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("recog.size_check"), std::string::npos) << e.what();
    }
    EXPECT_EQ(b.sim.seed, 7);
    EXPECT_THROW(b.registry().setFromJson("[1, 2]", "x.json"), Error);
}

TEST(Params, RenamedParametersAreFoundUnderTheirOldNames) {
    heft::hw::Settings s;
    s.registry().addRename("stereo.descriptor_gate", "stereo.descriptor_threshold");
    s.registry().set("stereo.descriptor_gate", "280");
    EXPECT_DOUBLE_EQ(s.stereo.descriptor_threshold, 280);
    EXPECT_EQ(s.registry().currentName("stereo.descriptor_gate"), "stereo.descriptor_threshold");
}
