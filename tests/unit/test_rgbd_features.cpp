// Paper 2's features: Radial orientation is rotation invariant, Local too; CyColor sees colour;
// Bag of Words with histogram intersection; the cluster mask is filled and says how.
#include "core/error.h"
#include "core/rgbd/bag_of_words.h"
#include "core/rgbd/object_mask.h"
#include "core/rgbd/rgbd_classifier.h"
#include "core/rgbd/rgbd_features.h"
#include "hw/sim/texture_set.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

using namespace heft;

namespace {

// A textured disc object on grey, and its mask; rotated by `deg` about the disc's centre.
void object(double deg, cv::Mat& image, cv::Mat& mask) {
    static const auto textures = hw::sim::TextureSet::procedural(2, 5);
    cv::Mat tex;
    cv::resize(textures.level(0, 0), tex, cv::Size(400, 400));
    image = cv::Mat(600, 600, CV_8UC3, cv::Scalar(90, 90, 90));
    mask = cv::Mat::zeros(600, 600, CV_8UC1);
    cv::circle(mask, cv::Point(300, 300), 170, 255, cv::FILLED);
    tex.copyTo(image(cv::Rect(100, 100, 400, 400)), mask(cv::Rect(100, 100, 400, 400)));
    cv::Mat r = cv::getRotationMatrix2D(cv::Point2f(300, 300), deg, 1.0);
    cv::warpAffine(image, image, r, image.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(90, 90, 90));
}

double selfSimilarityUnderRotation(const std::string& orientation, double deg) {
    RgbdFeatureParams p;
    p.orientation = orientation;
    cv::Mat a, am, b, bm;
    object(0, a, am);
    object(deg, b, bm);
    ObjectView va = extractObjectView(a, am, p), vb = extractObjectView(b, bm, p);
    Vocabulary v = Vocabulary::train(va.gray, 100, 1);
    return histogramIntersection(v.signature(va.gray), v.signature(vb.gray));
}

}  // namespace

TEST(RgbdFeatures, RadialAndLocalAreRotationInvariant) {
    for (double deg : {40.0, 135.0}) {
        double radial = selfSimilarityUnderRotation("radial", deg), local = selfSimilarityUnderRotation("local", deg);
        EXPECT_GT(radial, 0.6) << deg << " deg";
        EXPECT_GT(local, 0.6) << deg << " deg";
    }
}

TEST(RgbdFeatures, RadialOrientsAwayFromTheCentre) {
    RgbdFeatureParams p;
    cv::Mat img, mask;
    object(0, img, mask);
    ObjectView v = extractObjectView(img, mask, p);
    ASSERT_GT(v.keypoints.size(), 50u);
    EXPECT_NEAR(v.centre.x, 300, 1);
    for (const auto& k : v.keypoints) {
        double a = std::atan2(k.pt.y - v.centre.y, k.pt.x - v.centre.x) * 180 / M_PI;
        EXPECT_NEAR(std::remainder(k.angle - a, 360.0), 0, 1e-3);
    }
    EXPECT_EQ(v.color.cols, kCyColorSize);
    EXPECT_EQ(v.color.rows, v.gray.rows);
}

TEST(RgbdFeatures, CyColorTellsColoursApart) {
    RgbdFeatureParams p;
    auto viewOf = [&](cv::Scalar colour) {
        cv::Mat img(300, 300, CV_8UC3, cv::Scalar(200, 200, 200)), mask = cv::Mat::zeros(300, 300, CV_8UC1);
        for (int i = 0; i < 12; ++i) cv::circle(img, cv::Point(60 + (i % 4) * 60, 80 + (i / 4) * 70), 18, colour, cv::FILLED);
        cv::rectangle(mask, cv::Rect(20, 20, 260, 260), 255, cv::FILLED);
        return extractObjectView(img, mask, p);
    };
    ObjectView red = viewOf({30, 30, 220}), green = viewOf({30, 200, 40}), red2 = viewOf({40, 40, 210});
    cv::Mat all;
    all.push_back(red.color), all.push_back(green.color);
    Vocabulary v = Vocabulary::train(all, 8, 3);
    EXPECT_GT(histogramIntersection(v.signature(red.color), v.signature(red2.color)),
              histogramIntersection(v.signature(red.color), v.signature(green.color)) + 0.3);
}

TEST(RgbdFeatures, BagOfWordsAndIntersection) {
    std::vector<float> a = {0.5f, 0.5f, 0.f}, b = {0.f, 0.5f, 0.5f};
    EXPECT_DOUBLE_EQ(histogramIntersection(a, a), 1.0);
    EXPECT_DOUBLE_EQ(histogramIntersection(a, b), 0.5);
    cv::Mat d = (cv::Mat_<float>(4, 2) << 0, 0, 0.1f, 0, 10, 10, 10, 10.1f);
    Vocabulary v = Vocabulary::train(d, 2, 1);
    auto s = v.signature(d);
    EXPECT_FLOAT_EQ(s[0] + s[1], 1.f);
    EXPECT_FLOAT_EQ(s[0], 0.5f);
    EXPECT_THROW(Vocabulary::train(cv::Mat(), 2, 1), Error);
}

TEST(RgbdFeatures, EmptyMasksAreRefused) {
    RgbdFeatureParams p;
    cv::Mat img(100, 100, CV_8UC3, cv::Scalar::all(0)), mask = cv::Mat::zeros(100, 100, CV_8UC1);
    EXPECT_THROW(extractObjectView(img, mask, p), Error);
    Cloud cloud;
    cloud.width = 2, cloud.height = 1;
    cloud.xyz = {Eigen::Vector3f(0, 0, -1), Eigen::Vector3f(0, 0, -1)};  // behind the camera
    CameraIntrinsics2 cam{500, 500, 50, 50, cv::Size(100, 100)};
    try {
        projectClusterMask(cloud, {2, 2}, 2, Eigen::Isometry3d::Identity(), cam, 500);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("mask is empty"), std::string::npos);
    }
}

TEST(RgbdFeatures, ProjectedMasksAreFilled) {
    // A 10 cm square patch of points 1 m away on a 5 mm grid: a solid square in a camera of twice the focal length.
    Cloud cloud;
    std::vector<uint32_t> labels;
    for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 20; ++x) cloud.xyz.emplace_back(-0.05f + 0.005f * x, -0.05f + 0.005f * y, 1.f), labels.push_back(3);
    cloud.width = int(cloud.xyz.size());
    CameraIntrinsics2 cam{1000, 1000, 200, 200, cv::Size(400, 400)};
    ProjectedMask m = projectClusterMask(cloud, labels, 3, Eigen::Isometry3d::Identity(), cam, 500);
    EXPECT_EQ(m.projectedPoints, 400);
    double filled = cv::countNonZero(m.mask(cv::Rect(155, 155, 90, 90))) / (90.0 * 90.0);
    EXPECT_GT(filled, 0.99);
    EXPECT_NE(m.how().find("disc"), std::string::npos);
}


TEST(RgbdFeatures, RadialCentreIsTheTopsCentreDespiteStrayPoints) {
    // A 10 cm box on a table 1 m below the camera (plane -z + 1 = 0): its top at 0.9 m centred on
    // x = 7 cm, one side face seen, and three stray points 5 cm above the top far to the left (mixed
    // pixels at a depth edge). The centre must be the top's, not the strays'.
    Cloud cloud;
    std::vector<uint32_t> labels;
    auto add = [&](float x, float y, float z) { cloud.xyz.emplace_back(x, y, z), labels.push_back(2); };
    for (int y = 0; y <= 20; ++y)
        for (int x = 0; x <= 20; ++x) add(0.02f + 0.005f * x, -0.05f + 0.005f * y, 0.9f);
    for (int y = 0; y <= 20; ++y)
        for (int z = 1; z <= 20; ++z) add(0.02f, -0.05f + 0.005f * y, 0.9f + 0.005f * z);
    for (int k = 0; k < 3; ++k) add(-0.10f, 0.01f * k, 0.85f);
    cloud.width = int(cloud.xyz.size());
    CameraIntrinsics2 cam{1000, 1000, 400, 300, cv::Size(800, 600)};
    cv::Mat mask = cv::Mat::zeros(cam.size, CV_8UC1);
    cv::Point2f c = objectCentreInImage(cloud, labels, 2, {0, 0, -1, 1}, Eigen::Isometry3d::Identity(), cam, mask);
    // Within 6 px: the top band takes in the side face's upper centimetre (the strays alone would
    // put the centre 190 px to the left).
    EXPECT_NEAR(c.x, 400 + 1000 * 0.07 / 0.9, 6.0);
    EXPECT_NEAR(c.y, 300, 2.0);
}
