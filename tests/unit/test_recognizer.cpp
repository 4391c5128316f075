// Recognition with hand-made databases: Lowe's test against the nearest of another object, the
// rigid 3D check recovering a known pose among outliers, the homography check, and the reasons a
// rejected object gets.
#include "core/error.h"
#include "core/recog/recognizer.h"
#include "core/recog/test_set.h"
#include "teach_fixtures.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

using namespace heft;

namespace {

// Object o: n points on a 10 cm patch at 0.7 m, one view (snapshot), random descriptors.
void addObject(db::ObjectFeatureSet& set, const std::string& name, int n, unsigned seed,
               std::vector<Eigen::Vector3f>* points = nullptr, std::vector<cv::Mat>* descriptors = nullptr) {
    int o = int(set.objectNames.size());
    set.objectNames.push_back(name);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-0.05f, 0.05f);
    for (int i = 0; i < n; ++i) {
        Eigen::Vector3f p(u(rng), u(rng), 0.7f + u(rng));
        cv::Mat d = test::randomDescriptor(seed * 1000 + unsigned(i));
        set.objectOf.push_back(o), set.snapshotOf.push_back(o + 1), set.pointOf.push_back(int64_t(o) << 32 | i);
        set.positions_m.push_back(p);
        set.keypoints.emplace_back(320 + 500 * p.x() / p.z(), 240 + 500 * p.y() / p.z());
        set.imageSizeOf.emplace_back(640, 480);
        set.descriptors.push_back(d);
        if (points) points->push_back(p);
        if (descriptors) descriptors->push_back(d);
    }
}

// A mug (with its points and descriptors) and a cup of n features each.
struct MugAndCup {
    db::ObjectFeatureSet set;
    std::vector<Eigen::Vector3f> pts;
    std::vector<cv::Mat> desc;
};
MugAndCup mugAndCup(int n, unsigned seed) {
    MugAndCup m;
    addObject(m.set, "mug", n, seed, &m.pts, &m.desc);
    addObject(m.set, "cup", n, seed + 1);
    return m;
}

// A scene feature at q (left camera frame, focal 500 px) with descriptor d.
void addSceneFeature(SceneFeatures& scene, const Eigen::Vector3f& q, const cv::Mat& d) {
    scene.positions_m.push_back(q);
    scene.points.emplace_back(320 + 500 * q.x() / q.z(), 240 + 500 * q.y() / q.z());
    scene.descriptors.push_back(d);
}

}  // namespace

TEST(Recognizer, RigidCheckRecoversThePoseAmongOutliers) {
    auto [set, pts, desc] = mugAndCup(30, 1);
    Recognizer rec(set, RecognitionParams{});
    // The mug moved: 20 degrees about y and 5 cm to the right; 10 of its points seen again, plus
    // 40 unrelated scene features.
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(20 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(0.05, 0, 0.02);
    SceneFeatures scene;
    for (int i = 0; i < 10; ++i)
        addSceneFeature(scene, (T * pts[size_t(i)].cast<double>()).cast<float>(),
                        test::descriptorAt(desc[size_t(i)], 80, 77u + unsigned(i)));
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-0.3f, 0.3f);
    for (int i = 0; i < 40; ++i) {
        Eigen::Vector3f q(u(rng), u(rng), 1.0f + u(rng));
        addSceneFeature(scene, q, test::randomDescriptor(9000u + unsigned(i)));
    }
    Recognition r = rec.recognize(scene);
    ASSERT_EQ(r.detections.size(), 1u);
    const Detection& d = r.detections[0];
    EXPECT_EQ(d.object, "mug");
    EXPECT_EQ(d.inliers, 10);
    ASSERT_TRUE(d.pose);
    EXPECT_LT((d.pose->translation() - T.translation()).norm(), 1e-4);
    EXPECT_LT(Eigen::AngleAxisd(d.pose->linear().transpose() * T.linear()).angle(), 1e-3);
    for (int i = 10; i < 50; ++i) EXPECT_EQ(r.matchedObject[size_t(i)], -1) << "random feature " << i << " matched";
}

// Lowe's top-down matching: once the pose is accepted, a feature where the pose puts one of the
// mug's points and looking like it is the mug's, though the ratio test refused it (a look-alike
// in another object); a feature the ratio test gives the mug where no mug point lies is no inlier
// and not top-down matched, and the pose contradicts it (recog.pose_veto): not the mug's either,
// unless the veto is off.
TEST(Recognizer, TopDownMatchingFollowsThePoseNotTheRatio) {
    auto [set, pts, desc] = mugAndCup(30, 21);
    // The bowl has look-alikes of the mug's points 10..19 (printed with the same pattern).
    set.objectNames.push_back("bowl");
    for (int i = 10; i < 20; ++i) {
        set.objectOf.push_back(2), set.snapshotOf.push_back(3), set.pointOf.push_back(int64_t(2) << 32 | i);
        set.positions_m.emplace_back(0.3f, 0.f, 0.9f + 0.01f * float(i));
        set.keypoints.emplace_back(10.f * float(i), 10.f), set.imageSizeOf.emplace_back(640, 480);
        set.descriptors.push_back(test::descriptorAt(desc[size_t(i)], 40, 500u + unsigned(i)));
    }
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(-0.04, 0.01, 0.05);
    SceneFeatures scene;
    for (int i = 0; i < 20; ++i)  // the mug's points 0..19 where the pose puts them
        addSceneFeature(scene, (T * pts[size_t(i)].cast<double>()).cast<float>(),
                        test::descriptorAt(desc[size_t(i)], 80, 900u + unsigned(i)));
    for (int i = 20; i < 26; ++i)  // look-alikes of the mug's points 20..25 elsewhere in the scene
        addSceneFeature(scene, Eigen::Vector3f(-0.3f + 0.05f * float(i - 20), 0.2f, 1.1f),
                        test::descriptorAt(desc[size_t(i)], 80, 950u + unsigned(i)));
    scene.imageSize = {640, 480};

    RecognitionParams veto;
    veto.pose_veto = true;
    Recognition r = Recognizer(set, veto).recognize(scene);
    ASSERT_FALSE(r.detections.empty());
    EXPECT_EQ(r.detections[0].object, "mug");
    EXPECT_EQ(r.detections[0].topDownMatches, 10);
    for (int i = 0; i < 20; ++i) EXPECT_EQ(r.recognizedObject[size_t(i)], 0) << "mug point " << i;
    for (int i = 10; i < 20; ++i) EXPECT_EQ(r.matchedObject[size_t(i)], -1) << "the ratio test refuses point " << i;
    for (int i = 20; i < 26; ++i) {
        EXPECT_EQ(r.matchedObject[size_t(i)], 0) << "the ratio test gives look-alike " << i << " to the mug";
        EXPECT_EQ(r.confirmedObject[size_t(i)], -1) << "no mug point lies where look-alike " << i << " is";
        EXPECT_EQ(r.recognizedObject[size_t(i)], -1) << "the mug's pose contradicts look-alike " << i;
    }
    RecognitionParams off = veto;
    off.top_down = false;
    Recognition plain = Recognizer(set, off).recognize(scene);
    for (int i = 10; i < 20; ++i) EXPECT_EQ(plain.recognizedObject[size_t(i)], -1) << "point " << i;
    RecognitionParams noVeto;
    noVeto.pose_veto = false;
    Recognition kept = Recognizer(set, noVeto).recognize(scene);
    for (int i = 20; i < 26; ++i) EXPECT_EQ(kept.recognizedObject[size_t(i)], 0) << "without the veto, look-alike " << i;
}

// Two mugs in one stereo frame: the second one's matches are outliers of the first pose, and
// another rigid check makes them a detection of their own (recog.max_instances), with its pose;
// the veto leaves them to it. A match to the mug on neither (a lone look-alike) is nobody's.
TEST(Recognizer, EveryRigidInstanceIsItsOwnDetectionAndTheRestIsVetoed) {
    auto [set, pts, desc] = mugAndCup(30, 41);
    Eigen::Isometry3d A = Eigen::Isometry3d::Identity(), B = Eigen::Isometry3d::Identity();
    A.translation() = Eigen::Vector3d(-0.15, 0, 0.05);
    B.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
    B.translation() = Eigen::Vector3d(0.15, 0.02, 0.1);
    SceneFeatures scene;
    for (int i = 0; i < 12; ++i)  // the first mug: 12 points
        addSceneFeature(scene, (A * pts[size_t(i)].cast<double>()).cast<float>(),
                        test::descriptorAt(desc[size_t(i)], 80, 300u + unsigned(i)));
    for (int i = 12; i < 20; ++i)  // the second: 8 others
        addSceneFeature(scene, (B * pts[size_t(i)].cast<double>()).cast<float>(),
                        test::descriptorAt(desc[size_t(i)], 80, 300u + unsigned(i)));
    addSceneFeature(scene, Eigen::Vector3f(0.f, -0.25f, 1.2f), test::descriptorAt(desc[25], 80, 399u));  // a lone look-alike
    scene.imageSize = {640, 480};

    RecognitionParams veto;
    veto.pose_veto = true;
    Recognition r = Recognizer(set, veto).recognize(scene);
    ASSERT_EQ(r.detections.size(), 2u);
    for (const Detection& d : r.detections) {
        EXPECT_EQ(d.object, "mug");
        ASSERT_TRUE(d.pose);
    }
    EXPECT_EQ(r.detections[0].inliers, 12);
    EXPECT_EQ(r.detections[1].inliers, 8);
    EXPECT_LT((r.detections[0].pose->translation() - A.translation()).norm(), 1e-3);
    EXPECT_LT((r.detections[1].pose->translation() - B.translation()).norm(), 1e-3);
    for (int i = 0; i < 20; ++i) EXPECT_EQ(r.recognizedObject[size_t(i)], 0) << "mug point " << i;
    EXPECT_EQ(r.matchedObject[20], 0) << "the ratio test gives the look-alike to the mug";
    EXPECT_EQ(r.recognizedObject[20], -1) << "neither pose has a mug point there";

    RecognitionParams one = veto;
    one.max_instances = 1;
    Recognition single = Recognizer(set, one).recognize(scene);
    ASSERT_EQ(single.detections.size(), 1u);
    EXPECT_EQ(single.detections[0].inliers, 12);
    for (int i = 12; i < 20; ++i) EXPECT_EQ(single.recognizedObject[size_t(i)], -1) << "one instance: the pose contradicts " << i;
}

// A scene feature that looks like a mug feature but is twice its physical size (a poster of the
// mug's print across the room, say) is no match; with the check off it is.
TEST(Recognizer, SizeCheckRefusesAMatchOfAnotherPhysicalSize) {
    auto [set, pts, desc] = mugAndCup(10, 31);
    set.sizes_px.assign(set.positions_m.size(), 8.f);  // 8 px at 0.65-0.75 m, focal 500: 1.0-1.2 cm
    SceneFeatures scene;
    for (int i = 0; i < 2; ++i)  // a metre further away
        addSceneFeature(scene, pts[size_t(i)] + Eigen::Vector3f(0, 0, 1.0f), test::descriptorAt(desc[size_t(i)], 50, 70u + unsigned(i)));
    // Feature 0 is 8 px seen at ~1.7 m: 2.7 cm, more than twice the size. Feature 1 is 3 px: 1.0 cm, the same.
    scene.sizes_m = {8.f * scene.positions_m[0].z() / 500.f, 3.f * scene.positions_m[1].z() / 500.f};
    Recognition r = Recognizer(set, RecognitionParams{}).recognize(scene);
    EXPECT_EQ(r.matchedObject[0], -1);
    EXPECT_EQ(r.matchedObject[1], 0);
    RecognitionParams candidates;
    candidates.size_check = "candidates";  // every database feature here is of the other size
    Recognition c = Recognizer(set, candidates).recognize(scene);
    EXPECT_EQ(c.matchedObject[0], -1);
    EXPECT_EQ(c.matchedObject[1], 0);
    RecognitionParams off;
    off.size_check = "off";
    EXPECT_EQ(Recognizer(set, off).recognize(scene).matchedObject[0], 0);
    off.size_check = "bigger";
    EXPECT_THROW(Recognizer(set, off), Error);
}

TEST(Recognizer, FewMatchesAreRejectedWithTheReason) {
    auto [set, pts, desc] = mugAndCup(10, 3);
    Recognizer rec(set, RecognitionParams{});
    SceneFeatures scene;
    for (int i = 0; i < 2; ++i) {
        scene.positions_m.push_back(pts[size_t(i)]);
        scene.points.push_back(set.keypoints[size_t(i)]);
        scene.descriptors.push_back(desc[size_t(i)]);
    }
    Recognition r = rec.recognize(scene);
    EXPECT_TRUE(r.detections.empty());
    ASSERT_EQ(r.rejected.size(), 1u);
    EXPECT_NE(r.rejected[0].rejectedBecause.find("too few matches (2 < 3)"), std::string::npos)
        << r.rejected[0].rejectedBecause;
}

// A face that shows two sure matches (a small face, half of it on the outline) is completed by
// one whose nearest is the object, less sure of it (Lowe ratio 0.85: the cup has a look-alike):
// the rigid check takes it (recog.fit_ratio, recog.fit_distance), two more of the mug's points where its pose puts
// them bear it out (top-down; the ratio test refuses them), and the pose is the mug's. Without
// the looser matches, with one sure match and two looser ones, or with nothing to bear the pose
// out, there is no detection.
TEST(Recognizer, TwoSureMatchesAndALooserOneMakeADetection) {
    auto [set, pts, desc] = mugAndCup(10, 41);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(0.03, -0.02, 0.04);
    auto sceneWith = [&](int sure, int shown = 5) {
        SceneFeatures scene;
        std::vector<cv::Mat> seen;
        for (int i = 0; i < shown; ++i) {
            seen.push_back(test::descriptorAt(desc[size_t(i)], i < 3 ? 50 : 250, 60u + unsigned(i)));
            addSceneFeature(scene, (T * pts[size_t(i)].cast<double>()).cast<float>(), seen.back());
        }
        std::mt19937 rng(7);
        std::uniform_real_distribution<float> u(-0.3f, 0.3f);
        for (int i = 0; i < 30; ++i)
            addSceneFeature(scene, Eigen::Vector3f(u(rng), u(rng), 1.0f + u(rng)), test::randomDescriptor(7000u + unsigned(i)));
        scene.imageSize = {640, 480};
        db::ObjectFeatureSet s = set;
        for (int i = sure; i < 3; ++i) {  // the cup's look-alike of each mug point that is less sure
            s.objectOf.push_back(1), s.snapshotOf.push_back(2), s.pointOf.push_back(int64_t(1) << 32 | (100 + i));
            s.positions_m.emplace_back(0.2f, 0.1f * float(i), 0.8f), s.keypoints.emplace_back(50.f, 50.f);
            s.imageSizeOf.emplace_back(640, 480);
            s.descriptors.push_back(test::descriptorAt(seen[size_t(i)], 59, 80u + unsigned(i)));  // 50 / 59: 0.85
        }
        for (int i = 3; i < shown; ++i) {  // points 3 and 4: as like a cup point as the mug's (ratio 1)
            s.objectOf.push_back(1), s.snapshotOf.push_back(2), s.pointOf.push_back(int64_t(1) << 32 | (100 + i));
            s.positions_m.emplace_back(0.2f, 0.1f * float(i), 0.8f), s.keypoints.emplace_back(50.f, 50.f);
            s.imageSizeOf.emplace_back(640, 480);
            s.descriptors.push_back(test::descriptorAt(seen[size_t(i)], 250, 90u + unsigned(i)));
        }
        return std::make_pair(scene, s);
    };
    auto [scene, withLookAlike] = sceneWith(2);
    Recognition r = Recognizer(withLookAlike, RecognitionParams{}).recognize(scene);
    ASSERT_GT(r.nearestRatio[2], 0.8f);
    ASSERT_LT(r.nearestRatio[2], 0.9f);
    EXPECT_EQ(r.matchedObject[2], -1) << "the ratio test alone refuses it";
    ASSERT_EQ(r.detections.size(), 1u) << (r.rejected.empty() ? "" : r.rejected[0].rejectedBecause);
    EXPECT_EQ(r.detections[0].object, "mug");
    EXPECT_EQ(r.detections[0].inliers, 3);
    EXPECT_EQ(r.detections[0].topDownMatches, 2);
    for (int i = 0; i < 5; ++i) EXPECT_EQ(r.recognizedObject[size_t(i)], 0) << "mug point " << i;
    for (int i = 3; i < 5; ++i) EXPECT_EQ(r.matchedObject[size_t(i)], -1) << "the ratio test refuses mug point " << i;
    ASSERT_TRUE(r.detections[0].pose);
    EXPECT_LT((r.detections[0].pose->translation() - T.translation()).norm(), 1e-3);
    for (int i = 5; i < scene.descriptors.rows; ++i) EXPECT_EQ(r.recognizedObject[size_t(i)], -1) << "clutter " << i;

    RecognitionParams strict;
    strict.fit_ratio = strict.ratio;
    Recognition off = Recognizer(withLookAlike, strict).recognize(scene);
    EXPECT_TRUE(off.detections.empty());
    EXPECT_EQ(off.recognizedObject[2], -1);
    RecognitionParams near;
    near.fit_distance = 40;  // the looser match is 50 SIFT units away: not the same point seen again
    EXPECT_TRUE(Recognizer(withLookAlike, near).recognize(scene).detections.empty());
    RecognitionParams surer;
    surer.fit_anchor_ratio = 0.1;  // the two sure matches' ratios are about 0.15
    ASSERT_LT(r.nearestRatio[0], 0.3f);
    EXPECT_TRUE(Recognizer(withLookAlike, surer).recognize(scene).detections.empty());

    auto [scene1, oneSure] = sceneWith(1);
    Recognition one = Recognizer(oneSure, RecognitionParams{}).recognize(scene1);
    EXPECT_TRUE(one.detections.empty()) << "one sure match and two looser ones";
    EXPECT_EQ(one.recognizedObject[1], -1);
    EXPECT_EQ(one.recognizedObject[2], -1);

    auto [scene3, alone] = sceneWith(2, 3);
    Recognition bare = Recognizer(alone, RecognitionParams{}).recognize(scene3);
    EXPECT_TRUE(bare.detections.empty()) << "three features agree with the pose, five needed";
    ASSERT_FALSE(bare.rejected.empty());
    EXPECT_NE(bare.rejected[0].rejectedBecause.find("3 features agree with the pose (5 needed)"), std::string::npos)
        << bare.rejected[0].rejectedBecause;
}

// Lowe's test against the nearest of another object: a feature as close to two objects is
// ambiguous; one that is close to one object only matches it.
TEST(Recognizer, RatioAgainstTheNearestOfAnotherObject) {
    db::ObjectFeatureSet set;
    std::vector<cv::Mat> a, b;
    addObject(set, "a", 5, 5, nullptr, &a);
    addObject(set, "b", 5, 6, nullptr, &b);
    Recognizer rec(set, RecognitionParams{});
    SceneFeatures scene;
    scene.points.assign(2, cv::Point2f(10, 10));
    scene.descriptors.push_back(test::descriptorAt(a[0], 50, 1));  // close to a[0] only
    cv::Mat mid = (a[1] + b[1]) / 2;                                 // as close to a[1] as to b[1]
    scene.descriptors.push_back(mid);
    Recognition r = rec.recognize(scene);
    EXPECT_EQ(r.matchedObject[0], 0);
    EXPECT_EQ(r.matchedObject[1], -1);
}

TEST(Recognizer, BadParametersAreRefused) {
    RecognitionParams p;
    p.ratio = 1.5;
    EXPECT_THROW(Recognizer(db::ObjectFeatureSet{}, p), Error);
    p = RecognitionParams{};
    p.second_nearest = "nearest";
    EXPECT_THROW(Recognizer(db::ObjectFeatureSet{}, p), Error);
}

TEST(TestSet, MeanCiIsTheNormalIntervalOfTheMean) {
    MeanCi m = meanCi({0.4, 0.6, 0.5, 0.5});
    EXPECT_DOUBLE_EQ(m.mean, 0.5);
    double se = std::sqrt((0.01 + 0.01) / 3.0 / 4.0);
    EXPECT_NEAR(m.hi - m.mean, 1.96 * se, 1e-12);
    EXPECT_EQ(meanCi({}).n, 0);
}

// The arm database as negatives: a scene feature nearest to an arm feature matches no object,
// even when an object's feature is next (the arm's texture seen again); off, it would.
TEST(Recognizer, ArmFeaturesAreNegatives) {
    db::ObjectFeatureSet set;
    std::vector<cv::Mat> desc;
    addObject(set, "mug", 20, 11, nullptr, &desc);
    addObject(set, "cup", 20, 12);
    // An arm feature that looks like mug feature 0 (distance 60), and a scene feature between them,
    // nearer the arm (40) than the mug (~100).
    cv::Mat armD = test::descriptorAt(desc[0], 60, 3u);
    set.negatives = armD.clone();
    SceneFeatures scene;
    scene.descriptors = test::descriptorAt(armD, 40, 4u);
    scene.points.emplace_back(320, 240);
    scene.positions_m.emplace_back(0, 0, 0.7f);
    scene.imageSize = {640, 480};
    RecognitionParams on;
    Recognition withArm = Recognizer(set, on).recognize(scene);
    EXPECT_EQ(withArm.matchedObject[0], -1);
    RecognitionParams off;
    off.arm_negatives = false;
    Recognition without = Recognizer(set, off).recognize(scene);
    EXPECT_EQ(without.matchedObject[0], 0);  // the mug, by Lowe's test against the cup alone
}

// The KD-trees are randomised: built from the same database, they must be the same whatever the
// thread's OpenCV RNG went through before (fig8 in memory and compare on the stored files agree),
// and the caller's RNG is left as it was.
TEST(Recognizer, TheSameDatabaseGivesTheSameNeighboursInAnyProcessState) {
    db::ObjectFeatureSet set;
    for (int o = 0; o < 10; ++o) addObject(set, "object " + std::to_string(o), 500, unsigned(100 + o));
    SceneFeatures scene;
    for (int i = 0; i < 300; ++i) addSceneFeature(scene, {0, 0, 0.7f}, test::randomDescriptor(unsigned(90000 + i)));
    cv::theRNG() = cv::RNG(1);
    Recognition first = Recognizer(set, RecognitionParams{}).recognize(scene);
    cv::theRNG() = cv::RNG(777);
    cv::RNG expected = cv::theRNG();
    Recognizer second(set, RecognitionParams{});
    EXPECT_EQ(cv::theRNG().next(), expected.next()) << "the caller's RNG state was changed";
    Recognition again = second.recognize(scene);
    EXPECT_EQ(first.nearestRow, again.nearestRow);
    EXPECT_EQ(first.nearestDistance, again.nearestDistance);
}

// The stereo path's acceptance (rigid_chance.h): three mug points where the pose puts them among
// twenty matches, the rest scattered in the clutter the mug stands in (300 features in a 30 cm
// box, where small triangles are common), could be chance and are refused with the number of
// false alarms; the same three as all the mug's matches can hardly be chance and are kept.
TEST(Recognizer, ARigidFitChanceCouldGiveIsRefused) {
    auto [set, pts, desc] = mugAndCup(30, 51);
    Eigen::Isometry3d A = Eigen::Isometry3d::Identity();
    A.translation() = Eigen::Vector3d(0.05, 0.02, 0.1);
    std::mt19937 rng(52);
    std::uniform_real_distribution<float> u(-0.15f, 0.15f);
    auto inClutter = [&] { return Eigen::Vector3f(0.05f + u(rng), 0.02f + u(rng), 0.8f + u(rng)); };
    SceneFeatures clutter;
    for (int i = 0; i < 300; ++i) addSceneFeature(clutter, inClutter(), test::randomDescriptor(9000u + unsigned(i)));
    clutter.imageSize = {640, 480};
    SceneFeatures scene = clutter, few = clutter;
    for (int i = 0; i < 20; ++i) {
        const Eigen::Vector3f right = (A * pts[size_t(i)].cast<double>()).cast<float>();
        const Eigen::Vector3f wrong = inClutter();
        addSceneFeature(scene, i < 3 ? right : wrong, test::descriptorAt(desc[size_t(i)], 80, 500u + unsigned(i)));
        if (i < 3) addSceneFeature(few, right, test::descriptorAt(desc[size_t(i)], 80, 500u + unsigned(i)));
    }
    RecognitionParams params;
    params.fit_ratio = params.ratio;  // the strict check alone
    Recognition r = Recognizer(set, params).recognize(scene);
    EXPECT_TRUE(r.detections.empty());
    ASSERT_FALSE(r.rejected.empty());
    EXPECT_EQ(r.rejected[0].object, "mug");
    EXPECT_GE(r.rejected[0].inliers, 3);  // a wrong one may land by chance too
    EXPECT_GT(r.rejected[0].logNfa, 0);
    EXPECT_NE(r.rejected[0].rejectedBecause.find("could be chance: " + std::to_string(r.rejected[0].inliers) + " of 20 matches"),
              std::string::npos)
        << r.rejected[0].rejectedBecause;

    Recognition kept = Recognizer(set, params).recognize(few);
    ASSERT_EQ(kept.detections.size(), 1u);
    EXPECT_EQ(kept.detections[0].inliers, 3);
    EXPECT_LT(kept.detections[0].logNfa, 0);
}
