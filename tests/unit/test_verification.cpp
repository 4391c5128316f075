// The image path's verification rules (core/recog/verification.h), each with a case it must
// reject and one it must keep, and the recognizer using them: one evidence per location, the
// a-contrario acceptance, plausible homographies, arbitration between objects, every instance.
#include "core/eval/image_recognition_eval.h"
#include "core/recog/recognizer.h"
#include "core/recog/verification.h"
#include "teach_fixtures.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <random>

using namespace heft;

namespace {

cv::Mat homography(double a, double b, double c, double d, double e, double f, double g = 0, double h = 0) {
    return (cv::Mat_<double>(3, 3) << a, b, c, d, e, f, g, h, 1);
}

const cv::Size kModel(400, 300), kScene(1000, 800);

// An image-learned object: n keypoints spread over its 400x300 image, sizes 4-20 px.
void addImageObject(db::ObjectFeatureSet& set, const std::string& name, int n, unsigned seed) {
    const int o = int(set.objectNames.size());
    set.objectNames.push_back(name);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> x(0, float(kModel.width)), y(0, float(kModel.height)), s(4, 20);
    for (int i = 0; i < n; ++i) {
        set.objectOf.push_back(o), set.snapshotOf.push_back(o + 1), set.pointOf.push_back(int64_t(o) << 32 | i);
        set.keypoints.emplace_back(x(rng), y(rng));
        set.sizes_px.push_back(s(rng));
        set.positions_m.push_back(Eigen::Vector3f::Constant(NAN));
        set.imageSizeOf.push_back(kModel);
        set.descriptors.push_back(test::randomDescriptor(seed * 1000 + unsigned(i)));
    }
}

db::ObjectFeatureSet imageObject(const std::string& name, int n, unsigned seed) {
    db::ObjectFeatureSet set;
    addImageObject(set, name, n, seed);
    return set;
}

SceneFeatures emptyScene() {
    SceneFeatures scene;
    scene.imageSize = kScene;
    return scene;
}

// The object's first `count` features seen through H (sizes scaled as H does), descriptors near.
void showObject(SceneFeatures& scene, const db::ObjectFeatureSet& set, int object, const cv::Mat& H, int count,
                unsigned seed) {
    int shown = 0;
    for (size_t r = 0; r < set.objectOf.size() && shown < count; ++r) {
        if (set.objectOf[r] != object) continue;
        std::vector<cv::Point2f> in{set.keypoints[r]}, out;
        cv::perspectiveTransform(in, out, H);
        scene.points.push_back(out[0]);
        scene.sizes_px.push_back(set.sizes_px[r] * float(localScale(H, in[0])));
        scene.descriptors.push_back(test::descriptorAt(set.descriptors.row(int(r)), 60, seed + unsigned(shown)));
        ++shown;
    }
}

void addClutter(SceneFeatures& scene, int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> x(0, float(kScene.width)), y(0, float(kScene.height)), s(4, 20);
    for (int i = 0; i < n; ++i) {
        scene.points.emplace_back(x(rng), y(rng));
        scene.sizes_px.push_back(s(rng));
        scene.descriptors.push_back(test::randomDescriptor(70000u + seed * 100 + unsigned(i)));
    }
}

}  // namespace

TEST(Verification, OneCorrespondencePerSceneAndModelLocation) {
    // Scene keypoints 0 and 1 are one location (two orientations); model rows 0 and 1 likewise.
    std::vector<cv::Point2f> scene{{10, 10}, {10, 10}, {50, 50}, {80, 20}}, model{{5, 5}, {5, 5}, {30, 30}, {60, 10}};
    std::vector<int64_t> view{1, 1, 1, 1};
    std::vector<Correspondence> pairs{{0, 0, 90}, {1, 1, 80}, {2, 2, 50}, {3, 3, 70}, {3, 2, 40}};
    auto kept = oneToOne(pairs, scene, model, view);
    // (1, 1) beats (0, 0) at the shared location; (3, 2) takes model point 2 before (2, 2) can.
    ASSERT_EQ(kept.size(), 2u);
    EXPECT_EQ(kept[0].scene, 1);
    EXPECT_EQ(kept[1].scene, 3);
    EXPECT_EQ(kept[1].row, 2);
    // The same model location in another view is another piece of evidence.
    std::vector<int64_t> twoViews{1, 2, 1, 1};
    EXPECT_EQ(oneToOne({{0, 0, 90}, {2, 1, 80}}, scene, model, twoViews).size(), 2u);
}

TEST(Verification, PlausibleHomographiesAreKept) {
    HomographyLimits limits;
    EXPECT_EQ(implausibleHomography(homography(1, 0, 100, 0, 1, 100), kModel, kScene, 1, limits), "");
    // Rotated 30 degrees, half size, mild perspective: a painting photographed from the side.
    double c = 0.5 * std::cos(0.52), s = 0.5 * std::sin(0.52);
    EXPECT_EQ(implausibleHomography(homography(c, -s, 300, s, c, 200, 2e-4, 0), kModel, kScene, 1, limits), "");
}

TEST(Verification, ImplausibleHomographiesAreRejectedWithTheReason) {
    HomographyLimits limits;
    auto why = [&](const cv::Mat& H, double pixelScale = 1) { return implausibleHomography(H, kModel, kScene, pixelScale, limits); };
    EXPECT_NE(why(homography(-1, 0, 500, 0, 1, 100)).find("folds"), std::string::npos);            // mirrored
    EXPECT_NE(why(homography(2, 0, 0, 0, 0.2, 100)).find("stretched"), std::string::npos);         // 10:1
    EXPECT_NE(why(homography(1, 0, 100, 0, 1, 100, 0.005, 0)).find("perspective"), std::string::npos);  // 5.2x
    EXPECT_NE(why(homography(0.02, 0, 100, 0, 0.02, 100)).find("learned size"), std::string::npos);  // 1/50
    EXPECT_NE(why(homography(0.065, 0, 100, 0, 0.065, 100)).find("across"), std::string::npos);   // 26x20 px
    // The same outline is big enough at the working resolution of a 1000 px photo shown at 1/4...
    EXPECT_NE(why(homography(0.2, 0, 100, 0, 0.2, 100), 4).find("across"), std::string::npos);
    EXPECT_EQ(why(homography(0.2, 0, 100, 0, 0.2, 100), 1), "");
    EXPECT_NE(why(homography(1, 0, 850, 0, 1, 100)).find("inside the image"), std::string::npos);  // 150 of 400 px in
    EXPECT_NE(why(homography(1, 0, 100, 0, 1, 100, 0, -0.004)).find("behind the camera"), std::string::npos);
}

TEST(Verification, NumberOfFalseAlarms) {
    // 40 of 50 matches within 3 px on a 400x300 outline: no chance at all.
    EXPECT_LT(logNfaHomography(50, 40, 3, 400 * 300, 69), -50);
    // 6 of 50 on a small outline: chance explains them.
    EXPECT_GT(logNfaHomography(50, 6, 3, 60 * 60, 69), 0);
    // More inliers, or a larger outline for the same inliers, are less likely by chance.
    EXPECT_LT(logNfaHomography(50, 12, 3, 200 * 200, 10), logNfaHomography(50, 10, 3, 200 * 200, 10));
    EXPECT_LT(logNfaHomography(50, 10, 3, 400 * 400, 10), logNfaHomography(50, 10, 3, 200 * 200, 10));
    EXPECT_TRUE(std::isinf(logNfaHomography(50, 3, 3, 1e4, 1)));
}

TEST(Verification, OutlineOverlapAndIoU) {
    std::vector<cv::Point2f> a{{0, 0}, {100, 0}, {100, 100}, {0, 100}}, b{{50, 0}, {150, 0}, {150, 100}, {50, 100}},
        inner{{10, 10}, {30, 10}, {30, 30}, {10, 30}};
    EXPECT_NEAR(outlineIoU(a, b), 1.0 / 3, 1e-3);
    EXPECT_NEAR(outlineOverlap(a, b), 0.5, 1e-3);
    EXPECT_NEAR(outlineOverlap(a, inner), 1.0, 1e-3);
    EXPECT_NEAR(outlineArea(clipToImage(b, {100, 100})), 5000, 1);
}

TEST(Recognizer, ImageDetectionCountsEachLocationOnce) {
    db::ObjectFeatureSet set = imageObject("poster", 80, 3);
    Recognizer rec(set, RecognitionParams{});
    SceneFeatures scene = emptyScene();
    const cv::Mat H = homography(1.2, 0.1, 200, -0.1, 1.2, 150);
    showObject(scene, set, 0, H, 40, 11);
    // SIFT's repeats: each shown keypoint a second time at the same place, another orientation.
    const int n = scene.descriptors.rows;
    for (int i = 0; i < n; ++i) {
        scene.points.push_back(scene.points[size_t(i)]), scene.sizes_px.push_back(scene.sizes_px[size_t(i)]);
        scene.descriptors.push_back(test::descriptorAt(scene.descriptors.row(i), 40, 500u + unsigned(i)));
    }
    Recognition r = rec.recognize(scene);
    ASSERT_EQ(r.detections.size(), 1u);
    EXPECT_EQ(r.detections[0].inliers, 40);  // not 80
    RecognitionParams counted;
    counted.one_to_one = false;
    EXPECT_EQ(Recognizer(set, counted).recognize(scene).detections.at(0).inliers, 80);
}

TEST(Recognizer, ChanceInliersAreRejectedAndRealOnesKept) {
    db::ObjectFeatureSet set = imageObject("poster", 200, 4);
    Recognizer rec(set, RecognitionParams{});
    // Real: 25 of the poster's features where H puts them, among 300 others.
    SceneFeatures real = emptyScene();
    showObject(real, set, 0, homography(0.9, 0, 100, 0, 0.9, 100), 25, 21);
    addClutter(real, 300, 1);
    Recognition kept = rec.recognize(real);
    ASSERT_EQ(kept.detections.size(), 1u);
    EXPECT_LT(kept.detections[0].logNfa, -10);
    // Chance: 40 matches of the poster scattered at random, 8 of them happening to lie where a
    // small homography puts their model points (enough for the old rule of 5 inliers).
    SceneFeatures chance = emptyScene();
    const cv::Mat small = homography(0.15, 0, 600, 0, 0.15, 500);
    showObject(chance, set, 0, small, 8, 31);
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> x(0, float(kScene.width)), y(0, float(kScene.height));
    for (int i = 8; i < 40; ++i) {
        chance.points.emplace_back(x(rng), y(rng));
        chance.sizes_px.push_back(10);
        chance.descriptors.push_back(test::descriptorAt(set.descriptors.row(i), 60, 900u + unsigned(i)));
    }
    Recognition refused = rec.recognize(chance);
    EXPECT_TRUE(refused.detections.empty());
    ASSERT_FALSE(refused.rejected.empty());
    EXPECT_NE(refused.rejected[0].rejectedBecause.find("chance"), std::string::npos) << refused.rejected[0].rejectedBecause;
}

TEST(Recognizer, InliersMustHaveTheScaleTheHomographyPredicts) {
    db::ObjectFeatureSet set = imageObject("poster", 60, 5);
    Recognizer rec(set, RecognitionParams{});
    SceneFeatures scene = emptyScene();
    showObject(scene, set, 0, homography(1, 0, 100, 0, 1, 100), 30, 41);
    for (size_t i = 0; i < 10; ++i) scene.sizes_px[i] *= 3;  // ten matches of the wrong size
    Recognition r = rec.recognize(scene);
    ASSERT_EQ(r.detections.size(), 1u);
    EXPECT_EQ(r.detections[0].inliers, 20);
}

TEST(Recognizer, EveryInstanceOfAnObjectIsItsOwnDetection) {
    db::ObjectFeatureSet set = imageObject("product", 120, 6);
    Recognizer rec(set, RecognitionParams{});
    SceneFeatures scene = emptyScene();
    const cv::Mat left = homography(0.8, 0, 20, 0, 0.8, 100), right = homography(0.8, 0, 520, 0, 0.8, 120);
    showObject(scene, set, 0, left, 50, 51);
    showObject(scene, set, 0, right, 35, 61);
    addClutter(scene, 200, 2);
    Recognition r = rec.recognize(scene);
    ASSERT_EQ(r.detections.size(), 2u);
    std::vector<cv::Point2f> at{{0, 0}};
    for (const auto& d : r.detections) EXPECT_EQ(d.object, "product");
    EXPECT_GE(r.detections[0].inliers, 45);
    EXPECT_GE(r.detections[1].inliers, 30);
    // Each outline where its copy is.
    EXPECT_LT(std::abs(r.detections[0].corners[0].x - 20), 3);
    EXPECT_LT(std::abs(r.detections[1].corners[0].x - 520), 3);
    RecognitionParams one;
    one.max_instances = 1;
    EXPECT_EQ(Recognizer(set, one).recognize(scene).detections.size(), 1u);
}

TEST(Recognizer, TwoObjectsClaimingOneRegionAreArbitratedByEvidence) {
    // Two posters that share part of their features' look (a reprint with another title).
    db::ObjectFeatureSet set = imageObject("original", 100, 7);
    addImageObject(set, "reprint", 100, 8);
    Recognizer rec(set, RecognitionParams{});
    SceneFeatures scene = emptyScene();
    const cv::Mat H = homography(1, 0, 200, 0, 1, 200);
    showObject(scene, set, 0, H, 60, 71);
    // Where the original hangs, 12 features that look like the reprint's, placed where a slightly
    // shifted reprint would have them.
    showObject(scene, set, 1, homography(1, 0, 210, 0, 1, 205), 12, 81);
    Recognition r = rec.recognize(scene);
    ASSERT_EQ(r.detections.size(), 1u);
    EXPECT_EQ(r.detections[0].object, "original");
    bool arbitrated = false;
    for (const auto& d : r.rejected) arbitrated |= d.object == "reprint" && d.rejectedBecause.find("claims the region of 'original'") != std::string::npos;
    EXPECT_TRUE(arbitrated);
    // Apart, both are detected.
    SceneFeatures apart = emptyScene();
    showObject(apart, set, 0, homography(0.8, 0, 10, 0, 0.8, 10), 60, 71);
    showObject(apart, set, 1, homography(0.8, 0, 520, 0, 0.8, 400), 30, 81);
    EXPECT_EQ(rec.recognize(apart).detections.size(), 2u);
}

TEST(ImageRecognitionEval, ScoresByObjectAndOutline) {
    TruthImage truth;
    truth.name = "a";
    truth.instances.push_back({"mona", {{0, 0}, {100, 0}, {100, 100}, {0, 100}}});
    truth.instances.push_back({"", {{200, 0}, {300, 0}, {300, 100}, {200, 100}}});  // not in the database
    truth.instances.push_back({"scream", {{400, 0}, {500, 0}, {500, 100}, {400, 100}}});
    auto det = [](const std::string& o, float x) {
        Detection d;
        d.object = o;
        d.corners = {{x, 0}, {x + 100, 0}, {x + 100, 100}, {x, 100}};
        return d;
    };
    // Right; a second claim of the same instance; the wrong name; something on the unknown one.
    ImageScore s = scoreImage(truth, {det("mona", 2), det("mona", 5), det("scream", 0), det("mona", 205)}, 0.5);
    EXPECT_TRUE(s.detections[0].correct);
    EXPECT_FALSE(s.detections[1].correct);
    EXPECT_FALSE(s.detections[2].correct);
    EXPECT_FALSE(s.detections[3].correct);
    ASSERT_EQ(s.missed.size(), 1u);
    EXPECT_EQ(s.missed[0], 2);
    EXPECT_EQ(s.unknownCovered.size(), 1u);
    EXPECT_EQ(s.known, 2);
    EvalTotals t;
    addScore(t, truth, s);
    EXPECT_DOUBLE_EQ(t.precision(), 0.25);
    EXPECT_DOUBLE_EQ(t.recall(), 0.5);
    // An outline shifted by 60% of its width is no longer the same instance at IoU 0.5.
    EXPECT_FALSE(scoreImage(truth, {det("mona", 60)}, 0.5).detections[0].correct);
}

// Issue 38: identity-only truth (the grocery set: "corners": null). A detection naming the photo's
// product finds it wherever it lies, a second one of it is neither right nor false, another
// product named is false; on a photo of a product not in the database any detection is false.
TEST(ImageRecognitionEval, IdentityTruthScoresByTheProductNamed) {
    TruthImage milk{"milk", "", {{"arla-milk", {}}}};
    auto det = [](const std::string& o, float x) {
        Detection d;
        d.object = o;
        d.corners = {{x, 0}, {x + 100, 0}, {x + 100, 100}, {x, 100}};
        return d;
    };
    ImageScore s = scoreImage(milk, {det("arla-milk", 0), det("arla-milk", 300), det("arla-lactose-milk", 600)}, 0.5);
    EXPECT_TRUE(s.detections[0].correct);
    EXPECT_TRUE(s.detections[1].duplicate && !s.detections[1].correct);
    EXPECT_FALSE(s.detections[2].correct || s.detections[2].duplicate);
    EXPECT_TRUE(s.missed.empty());
    EvalTotals t;
    addScore(t, milk, s);
    EXPECT_EQ(t.duplicates, 1);
    EXPECT_DOUBLE_EQ(t.precision(), 0.5);  // one right, one false; the duplicate counts for neither
    EXPECT_DOUBLE_EQ(t.recall(), 1.0);
    // Not found: missed.
    EXPECT_EQ(scoreImage(milk, {}, 0.5).missed.size(), 1u);
    // Its product left out of the database: now unknown, and any detection on the photo is false.
    TruthImage unknown = withObjectsUnknown({milk}, {"arla-milk"}).front();
    ImageScore u = scoreImage(unknown, {det("arla-milk", 0)}, 0.5);
    EXPECT_FALSE(u.detections[0].correct || u.detections[0].duplicate);
    EXPECT_EQ(u.unknownCovered.size(), 1u);
    EXPECT_EQ(u.known, 0);
    EXPECT_EQ(truthScoring({milk}), "identity");
    TruthImage outlined{"painting", "", {{"mona", {{0, 0}, {100, 0}, {100, 100}, {0, 100}}}}};
    EXPECT_EQ(truthScoring({outlined}), "outline");
    EXPECT_EQ(truthScoring({milk, outlined}), "mixed");
}

TEST(ImageRecognitionEval, LabelMasksGiveOutlines) {
    cv::Mat labels(100, 200, CV_8U, cv::Scalar(0));
    labels(cv::Rect(10, 20, 50, 40)).setTo(2);   // an object of the database
    labels(cv::Rect(120, 10, 30, 30)).setTo(3);  // one it does not hold
    TruthImage t = truthFromLabels("img", labels, {{2, "mug"}, {3, "vase"}, {4, "absent"}}, {"mug"});
    ASSERT_EQ(t.instances.size(), 2u);
    EXPECT_EQ(t.instances[0].object, "mug");
    EXPECT_EQ(t.instances[1].object, "");
    std::vector<cv::Point2f> rect{{10, 20}, {59, 20}, {59, 59}, {10, 59}};
    EXPECT_GT(outlineIoU(t.instances[0].outline, rect), 0.99);
}
