// The acceptance tests as named stages (core/recog/acceptance): each pipeline's tests have names
// of their own and read parameters the registry knows, and a candidate refused says which test
// refused it and why.
#include "core/recog/acceptance/acceptance_test.h"
#include "hw/settings.h"

#include <gtest/gtest.h>

#include <set>

namespace heft {
namespace {

TEST(AcceptanceStages, EachTestHasItsOwnNameAndRegistryParameters) {
    hw::Settings settings;
    std::set<std::string> names{kStageMatches, kStageFit, kStageArbitration, kStageLayout};
    for (auto pipeline : {imageAcceptanceTests(), rigidAcceptanceTests()}) {
        EXPECT_FALSE(pipeline.empty());
        for (const AcceptanceTest& t : pipeline) {
            EXPECT_TRUE(names.insert(t.name).second) << t.name << " is named twice";
            EXPECT_FALSE(t.parameters.empty()) << t.name;
            for (const char* p : t.parameters) EXPECT_TRUE(settings.registry().has(p)) << t.name << ": " << p;
        }
    }
}

struct ImageCandidate {
    SceneFeatures scene;
    RecognitionParams params;
    Detection d;
    ImageCandidate() {
        scene.imageSize = {640, 480};
        d.homography = cv::Mat::eye(3, 3, CV_64F);
        d.corners = {{100, 100}, {300, 100}, {300, 300}, {100, 300}};
        d.viewMatches = 30, d.inliers = 25;
    }
    bool run() { return runAcceptance(imageAcceptanceTests(), d, {scene, params, {200, 200}, 2}); }
};

TEST(AcceptanceStages, AGoodHomographyPassesEveryTestAndIsMeasured) {
    ImageCandidate c;
    EXPECT_TRUE(c.run()) << c.d.rejectedBy << ": " << c.d.rejectedBecause;
    EXPECT_TRUE(c.d.rejectedBy.empty());
    EXPECT_LT(c.d.logNfa, c.params.max_log_nfa);  // the chance test measured it
}

TEST(AcceptanceStages, ARefusedCandidateNamesTheTestThatRefusedIt) {
    ImageCandidate few;
    few.d.inliers = 4;
    EXPECT_FALSE(few.run());
    EXPECT_EQ(few.d.rejectedBy, "enough_homography_inliers");
    EXPECT_EQ(few.d.rejectedBecause, "too few inliers (4 < 5)");

    ImageCandidate tiny;  // the model shrunk to a few pixels: no camera sees a flat object so
    tiny.d.homography.at<double>(0, 0) = tiny.d.homography.at<double>(1, 1) = 0.01;
    EXPECT_FALSE(tiny.run());
    EXPECT_EQ(tiny.d.rejectedBy, "plausible_homography");

    ImageCandidate chance;  // a few inliers among many matches over the whole image
    chance.d.viewMatches = 400, chance.d.inliers = 6;
    chance.d.corners = {{0, 0}, {640, 0}, {640, 480}, {0, 480}};
    EXPECT_FALSE(chance.run());
    EXPECT_EQ(chance.d.rejectedBy, "homography_not_chance");
    EXPECT_NE(chance.d.rejectedBecause.find("could be chance"), std::string::npos);
}

TEST(AcceptanceStages, TheRigidPipelineRefusesFewInliersThenChance) {
    SceneFeatures scene;
    RecognitionParams params;
    Detection d;
    d.inliers = 2, d.viewMatches = 10, d.logNfa = -3;
    EXPECT_FALSE(runAcceptance(rigidAcceptanceTests(), d, {scene, params, {}, 1}));
    EXPECT_EQ(d.rejectedBy, "enough_rigid_inliers");
    d = Detection{};
    d.inliers = 8, d.viewMatches = 10, d.logNfa = 2;
    EXPECT_FALSE(runAcceptance(rigidAcceptanceTests(), d, {scene, params, {}, 1}));
    EXPECT_EQ(d.rejectedBy, "rigid_not_chance");
    d.logNfa = -2;
    d.rejectedBy.clear(), d.rejectedBecause.clear();
    EXPECT_TRUE(runAcceptance(rigidAcceptanceTests(), d, {scene, params, {}, 1}));
}

}  // namespace
}  // namespace heft
