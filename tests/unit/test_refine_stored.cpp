// Refinement over a stored database, planned before it is applied: the plan says what it would
// relabel per object and writes nothing; applying writes it in one go, and is refused when the
// database changed in between.
#include "core/db/object_database.h"
#include "core/db/refine_stored.h"
#include "core/error.h"
#include "shared_features_fixture.h"
#include "test_support.h"

#include <gtest/gtest.h>

using namespace heft;
using heft::db::ObjectDatabase;

namespace {

using test::objectLabelled;

class RefineStoredTest : public ::testing::Test {
protected:
    void SetUp() override {
        path_ = test::freshDatabasePath(test::scratchDir("refine-stored"), ::testing::UnitTest::GetInstance()->current_test_info()->name());
        ObjectDatabase db(path_.string(), ObjectDatabase::Access::ReadWrite);
        test::teachObjectsSharingFeatures(db, {"cube", "mug"}, 10, 25);
    }
    std::filesystem::path path_;
};

}  // namespace

TEST_F(RefineStoredTest, APlanSaysWhatEachObjectWouldLoseAndWritesNothing) {
    ObjectDatabase db(path_.string(), ObjectDatabase::Access::ReadWrite);
    auto plan = db::planRefinement(db, RefineParams{});
    ASSERT_TRUE(plan);
    EXPECT_EQ(plan->summary.objects, 2u);
    EXPECT_EQ(plan->summary.report.marked, 50u);  // the 25 shared features of each object
    ASSERT_EQ(plan->perObject.size(), 2u);
    for (const auto& o : plan->perObject) {
        EXPECT_EQ(o.objectFeatures, 35u) << o.object;
        EXPECT_EQ(o.toArm, 25u) << o.object;
    }
    EXPECT_EQ(objectLabelled(db, "cube"), 35u);  // nothing written
    db::applyRefinement(db, *plan);
    EXPECT_EQ(objectLabelled(db, "cube"), 10u);
    EXPECT_EQ(objectLabelled(db, "mug"), 10u);
    EXPECT_TRUE(db.check().empty());
}

TEST_F(RefineStoredTest, APlanIsRefusedOnceTheLabelsChangedAndNothingIsWritten) {
    ObjectDatabase db(path_.string(), ObjectDatabase::Access::ReadWrite);
    auto plan = db::planRefinement(db, RefineParams{});
    ASSERT_TRUE(plan);
    // A review saved in between: the operator sets one of the cube's features to background.
    auto objects = db.taughtObjects();
    objects[0].snapshots[0].features[0].label = FeatureLabel::Background;
    objects[0].snapshots[0].features[0].operatorSet = true;
    db.updateLabels(objects);
    try {
        db::applyRefinement(db, *plan);
        FAIL() << "applied over a changed database";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("changed since the refinement was planned"), std::string::npos) << e.what();
    }
    EXPECT_EQ(objectLabelled(db, "mug"), 35u);
    EXPECT_EQ(objectLabelled(db, "cube"), 34u);  // the review's change alone
}

TEST_F(RefineStoredTest, OneObjectHasNothingToCompare) {
    ObjectDatabase db(path_.string(), ObjectDatabase::Access::ReadWrite);
    db.deleteObject("mug");
    EXPECT_FALSE(db::planRefinement(db, RefineParams{}));
    EXPECT_FALSE(db::refineStoredObjects(db, RefineParams{}));
}
