// The image path's second look (recog.second_look_votes) and the ratio's rank (recog.ratio_rank):
// a reference whose features have a look-alike in another reference (a neighbouring tile of the
// same painting) fails the ratio
// test with all but its distinctive features; looked at again with Lowe's test within its own
// learned view, it is found, and the look-alike is not.
#include "core/recog/recognizer.h"
#include "teach_fixtures.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using namespace heft;

namespace {

constexpr int kFeatures = 40, kDistinctive = 2;

// One image-learned view of 200 x 200 px: features at `points` with `descriptors`.
void addLearnedImage(db::ObjectFeatureSet& set, const std::string& name, const std::vector<cv::Point2f>& points,
                     const std::vector<cv::Mat>& descriptors) {
    const int o = int(set.objectNames.size());
    set.objectNames.push_back(name);
    for (size_t i = 0; i < points.size(); ++i) {
        set.objectOf.push_back(o), set.snapshotOf.push_back(o + 1), set.pointOf.push_back(int64_t(o) << 32 | int64_t(i));
        set.keypoints.push_back(points[i]);
        set.sizes_px.push_back(0.f);
        set.positions_m.push_back(Eigen::Vector3f::Constant(NAN));
        set.imageSizeOf.emplace_back(200, 200);
        set.descriptors.push_back(descriptors[i]);
    }
}

// `from` moved by `distance` at right angles to `across` (so its distance to from + across is known).
cv::Mat movedAcross(const cv::Mat& from, const cv::Mat& across, double distance, unsigned seed) {
    cv::Mat r = test::randomDescriptor(seed) - from;
    r -= across * (r.dot(across) / across.dot(across));
    return from + r * (distance / cv::norm(r));
}

struct Scene {
    db::ObjectFeatureSet set;
    SceneFeatures scene;
};

// "tile" and its look-alike "neighbour": every feature of the tile but the first two has a
// copy in the neighbour (elsewhere in its picture) that the photo's feature is 68 from, against
// 60 from the tile's own: nearest the tile, ratio 0.88, so the ratio test fails it.
Scene tileWithALookAlike() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(10.f, 190.f);
    std::vector<cv::Point2f> tilePoints, neighbourPoints, photoPoints;
    std::vector<cv::Mat> tile, neighbour;
    Scene s;
    const double a = 20 * CV_PI / 180;
    for (int i = 0; i < kFeatures; ++i) {
        tilePoints.emplace_back(u(rng), u(rng));
        neighbourPoints.emplace_back(u(rng), u(rng));
        const cv::Point2f p = tilePoints.back();
        photoPoints.emplace_back(float(150 + 1.5 * (std::cos(a) * p.x - std::sin(a) * p.y)),
                                 float(80 + 1.5 * (std::sin(a) * p.x + std::cos(a) * p.y)));
        tile.push_back(test::randomDescriptor(100 + unsigned(i)));
        const cv::Mat seen = test::descriptorAt(tile.back(), 60.f, 500 + unsigned(i));
        neighbour.push_back(i < kDistinctive ? test::randomDescriptor(900 + unsigned(i))
                                             : movedAcross(seen, seen - tile.back(), 68.0, 700 + unsigned(i)));
        s.scene.points.push_back(photoPoints.back());
        s.scene.descriptors.push_back(seen);
    }
    addLearnedImage(s.set, "tile", tilePoints, tile);
    addLearnedImage(s.set, "neighbour", neighbourPoints, neighbour);
    s.scene.imageSize = cv::Size(640, 480);
    return s;
}

bool detected(const Recognition& r, const std::string& name) {
    return std::any_of(r.detections.begin(), r.detections.end(), [&](const Detection& d) { return d.object == name; });
}

}  // namespace

TEST(SecondLook, AReferenceWhoseFeaturesHaveALookAlikeIsFoundWithinItsView) {
    const Scene s = tileWithALookAlike();
    RecognitionParams off;
    off.layout = false;
    const Recognition first = Recognizer(s.set, off).recognize(s.scene);
    int tileMatches = 0;
    for (int o : first.matchedObject) tileMatches += o == 0;
    EXPECT_EQ(tileMatches, kDistinctive) << "only the distinctive features pass the ratio test";
    EXPECT_FALSE(detected(first, "tile"));

    RecognitionParams on = off;
    on.second_look_votes = 2;
    const Recognition second = Recognizer(s.set, on).recognize(s.scene);
    ASSERT_TRUE(detected(second, "tile"));
    EXPECT_FALSE(detected(second, "neighbour"));
    EXPECT_GE(second.detections[0].inliers, kFeatures - 2);
    EXPECT_TRUE(std::none_of(second.rejected.begin(), second.rejected.end(),
                             [](const Detection& d) { return d.object == "tile"; }))
        << "the first look's refusal is superseded";

    RecognitionParams more = on;
    more.second_look_votes = kDistinctive + 1;  // the tile's evidence is below what a second look needs
    EXPECT_FALSE(detected(Recognizer(s.set, more).recognize(s.scene), "tile"));
}

// recog.ratio_rank 2: the ratio's denominator is the nearest of the second other object, so one
// look-alike (the neighbour) no longer fails the tile's features; with Lowe's rank 1 it does.
TEST(RatioRank, OneLookAlikeDoesNotHideAReferenceAtRankTwo) {
    const Scene s = tileWithALookAlike();
    RecognitionParams lowe;
    lowe.layout = false;
    EXPECT_FALSE(detected(Recognizer(s.set, lowe).recognize(s.scene), "tile"));
    RecognitionParams rank2 = lowe;
    rank2.ratio_rank = 2;
    const Recognition r = Recognizer(s.set, rank2).recognize(s.scene);
    int tileMatches = 0;
    for (int o : r.matchedObject) tileMatches += o == 0;
    EXPECT_GE(tileMatches, kFeatures - 2);
    EXPECT_TRUE(detected(r, "tile"));
    EXPECT_FALSE(detected(r, "neighbour"));
}
