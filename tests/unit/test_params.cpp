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
