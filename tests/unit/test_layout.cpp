// The layout check (core/recog/layout.h): a picture's layout ignores light and tells pictures
// apart, a framed picture on a wall is proposed as a region, and the recognizer accepts a region
// by its layout only when unrelated learned pictures are rarely as close.
#include "core/recog/layout.h"
#include "core/recog/recognizer.h"
#include "core/recog/verification.h"
#include "teach_fixtures.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <random>

using namespace heft;

namespace {

// A smooth picture: 6x6 random values, enlarged (what a painting's layout is at 16 x 16 cells).
cv::Mat picture(unsigned seed, cv::Size size = {300, 400}) {
    cv::Mat cells(6, 6, CV_8UC3);
    cv::RNG rng(seed);
    rng.fill(cells, cv::RNG::UNIFORM, cv::Scalar::all(30), cv::Scalar::all(220));
    cv::Mat out;
    cv::resize(cells, out, size, 0, 0, cv::INTER_CUBIC);
    return out;
}

// Image-learned objects, each with its picture kept as learn-image keeps it and a few features.
db::ObjectFeatureSet pictures(int n) {
    db::ObjectFeatureSet set;
    for (int o = 0; o < n; ++o) {
        set.objectNames.push_back("painting " + std::to_string(o));
        for (int i = 0; i < 4; ++i) {
            set.objectOf.push_back(o), set.snapshotOf.push_back(100 + o), set.pointOf.push_back(int64_t(o) << 32 | i);
            set.keypoints.emplace_back(20.f + 50.f * float(i), 30.f);
            set.sizes_px.push_back(8);
            set.positions_m.push_back(Eigen::Vector3f::Constant(NAN));
            set.imageSizeOf.emplace_back(300, 400);
            set.descriptors.push_back(test::randomDescriptor(unsigned(1000 * o + i)));
        }
        cv::imencode(".jpg", picture(unsigned(7 + o)), set.pictureOf[100 + o]);
    }
    return set;
}

// A scene whose only region is the given picture, seen at the given place.
SceneFeatures sceneWithRegion(const cv::Mat& shown, const std::vector<cv::Point2f>& outline) {
    SceneFeatures scene;
    scene.imageSize = {1000, 800};
    scene.descriptors.create(0, 128, CV_32F);
    scene.regions.push_back({outline, layoutOf(shown), double(shown.cols) / shown.rows});
    return scene;
}

const std::vector<cv::Point2f> kOutline{{100, 100}, {400, 100}, {400, 500}, {100, 500}};

}  // namespace

TEST(Layout, IgnoresLightAndTellsPicturesApart) {
    const cv::Mat a = picture(1), b = picture(2);
    cv::Mat darker;
    a.convertTo(darker, -1, 0.5, 20);  // half the contrast, another exposure
    EXPECT_LT(layoutDistance(layoutOf(a), layoutOf(darker)), 0.02);
    EXPECT_GT(layoutDistance(layoutOf(a), layoutOf(b)), 0.5);
    EXPECT_TRUE(layoutOf(cv::Mat(200, 200, CV_8UC3, cv::Scalar::all(128))).empty()) << "a flat picture has no layout";
    EXPECT_TRUE(layoutOf(cv::Mat(5, 5, CV_8UC3, cv::Scalar::all(1))).empty());
}

TEST(Layout, AFramedPictureOnAWallIsProposedAndABlankWallIsNot) {
    cv::Mat wall(800, 1000, CV_8UC3, cv::Scalar(200, 205, 210));
    EXPECT_TRUE(quadProposals(wall, {}).empty());
    // A dark frame seen a little from the side, the picture inside it.
    const std::vector<cv::Point> frame{{300, 150}, {700, 180}, {690, 650}, {310, 640}};
    cv::fillConvexPoly(wall, frame, cv::Scalar(30, 30, 30), cv::LINE_AA);
    auto found = quadProposals(wall, {});
    std::vector<cv::Point2f> truth(frame.begin(), frame.end());
    double best = 0;
    for (const auto& q : found) best = std::max(best, outlineIoU(q, truth));
    EXPECT_GT(best, 0.9) << found.size() << " proposals";
    // A small square, 0.45% of the image: below recog.layout_min_area (2%).
    cv::Mat small(800, 1000, CV_8UC3, cv::Scalar(200, 205, 210));
    cv::rectangle(small, cv::Rect(100, 100, 60, 60), cv::Scalar(30, 30, 30), cv::FILLED);
    EXPECT_TRUE(quadProposals(small, {}).empty());
}

TEST(Recognizer, ARegionIsKnownByItsLayoutWhenUnrelatedPicturesAreNotAsClose) {
    const db::ObjectFeatureSet set = pictures(30);
    const Recognizer rec(set, RecognitionParams{});
    // Painting 3 as a photo shows it: another exposure, a little blurred.
    cv::Mat shown;
    cv::GaussianBlur(picture(10), shown, cv::Size(5, 5), 0);
    shown.convertTo(shown, -1, 0.8, 25);
    Recognition r = rec.recognize(sceneWithRegion(shown, kOutline));
    ASSERT_EQ(r.detections.size(), 1u);
    EXPECT_EQ(r.detections[0].object, "painting 3");
    EXPECT_EQ(r.detections[0].evidence, "layout");
    EXPECT_EQ(r.detections[0].corners, kOutline);
    EXPECT_LT(r.detections[0].logNfa, 0);

    // A picture the database does not hold: its nearest is as close as unrelated ones are.
    Recognition unknown = rec.recognize(sceneWithRegion(picture(99), kOutline));
    EXPECT_TRUE(unknown.detections.empty());
    ASSERT_EQ(unknown.rejected.size(), 1u);
    EXPECT_NE(unknown.rejected[0].rejectedBecause.find("layout: unrelated pictures come as close"), std::string::npos)
        << unknown.rejected[0].rejectedBecause;

    // Of the wrong shape (twice as wide as tall), painting 3 is not what the region shows.
    cv::Mat wide;
    cv::resize(shown, wide, cv::Size(600, 300));
    Recognition other = rec.recognize(sceneWithRegion(wide, kOutline));
    for (const auto& d : other.detections) EXPECT_NE(d.object, "painting 3");

    // Three learned pictures (three pairs) say too little of chance to accept one of two regions
    // even when it is one of them exactly: NFA >= 2 * 2 / 2.
    SceneFeatures two = sceneWithRegion(picture(8), kOutline);
    two.regions.push_back(sceneWithRegion(picture(98), {{500, 100}, {800, 100}, {800, 500}, {500, 500}}).regions[0]);
    EXPECT_TRUE(Recognizer(pictures(3), RecognitionParams{}).recognize(two).detections.empty());
    // Switched off, regions are not looked at.
    RecognitionParams off;
    off.layout = false;
    EXPECT_TRUE(Recognizer(set, off).recognize(sceneWithRegion(shown, kOutline)).detections.empty());
}
