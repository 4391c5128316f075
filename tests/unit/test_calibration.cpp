#include "core/calibration.h"
#include "core/error.h"
#include "test_support.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

using heft::Error;
using heft::StereoCalibration;
using namespace heft::test;

TEST(Calibration, MiddleburyCalibTxt) {
    auto dir = scratchDir("mb");
    writeText(dir / "calib.txt",
              "cam0=[994.978 0 311.193; 0 994.978 254.877; 0 0 1]\ncam1=[994.978 0 342.279; 0 994.978 254.877; 0 0 1]\n"
              "doffs=31.086\nbaseline=193.001\nwidth=741\nheight=500\nndisp=70\n");
    auto c = StereoCalibration::load((dir / "calib.txt").string());
    EXPECT_EQ(c.imageSize(), cv::Size(741, 500));
    EXPECT_DOUBLE_EQ(c.fx(), 994.978);
    EXPECT_NEAR(c.baseline_m(), 0.193001, 1e-9);
    EXPECT_FALSE(c.needsRemap());
    // Middlebury: Z = f B / (d + doffs)
    double d = 40.0;
    EXPECT_NEAR(c.depthAtDisparity(d), 994.978 * 0.193001 / (d + 31.086), 1e-9);
    EXPECT_NEAR(c.disparityAtDepth(c.depthAtDisparity(d)), d, 1e-9);
}

TEST(Calibration, OpenCvYamlRoundTripAndRectification) {
    auto dir = scratchDir("ocv");
    auto ideal = StereoCalibration::rectified({640, 480}, 500, 500, 319.5, 239.5, 0.12);
    ideal.save((dir / "calib.yml").string());
    auto back = StereoCalibration::load((dir / "calib.yml").string());
    EXPECT_FALSE(back.needsRemap());
    EXPECT_DOUBLE_EQ(back.baseline_m(), 0.12);
    EXPECT_DOUBLE_EQ(back.fx(), 500);

    // A raw pair with distortion and a small rotation must be rectified.
    cv::Mat M = (cv::Mat_<double>(3, 3) << 520, 0, 320, 0, 520, 240, 0, 0, 1);
    cv::Mat D = (cv::Mat_<double>(1, 5) << -0.1, 0.01, 0, 0, 0);
    cv::Mat rvec = (cv::Mat_<double>(3, 1) << 0.01, -0.02, 0.005), R;
    cv::Rodrigues(rvec, R);
    cv::Mat T = (cv::Mat_<double>(3, 1) << -0.11, 0.002, 0.001);
    auto raw = StereoCalibration::fromRaw({640, 480}, M, D, M, D, R, T, "test");
    EXPECT_TRUE(raw.needsRemap());
    EXPECT_NEAR(raw.baseline_m(), cv::norm(T), 1e-3);
}

TEST(Calibration, OpenCvSampleSplitFiles) {
    auto dir = scratchDir("split");
    {
        cv::FileStorage fi((dir / "intrinsics.yml").string(), cv::FileStorage::WRITE);
        cv::Mat M = (cv::Mat_<double>(3, 3) << 500, 0, 320, 0, 500, 240, 0, 0, 1);
        fi << "M1" << M << "D1" << cv::Mat::zeros(1, 5, CV_64F) << "M2" << M << "D2" << cv::Mat::zeros(1, 5, CV_64F);
        cv::FileStorage fe((dir / "extrinsics.yml").string(), cv::FileStorage::WRITE);
        fe << "R" << cv::Mat::eye(3, 3, CV_64F) << "T" << (cv::Mat_<double>(3, 1) << -0.1, 0, 0);
    }
    auto c = StereoCalibration::load((dir / "extrinsics.yml").string(), {640, 480});
    EXPECT_NEAR(c.baseline_m(), 0.1, 1e-12);
    EXPECT_THROW(StereoCalibration::load((dir / "extrinsics.yml").string()), Error);  // no image size
}

TEST(Calibration, EurocSensorYamlPair) {
    HEFT_REQUIRE_SHARED("stereo/euroc-micro/mav0/cam0/sensor.yaml");
    auto c = StereoCalibration::load(sharedData("stereo/euroc-micro/mav0").string());
    EXPECT_TRUE(c.needsRemap());
    EXPECT_EQ(c.imageSize(), cv::Size(752, 480));
    EXPECT_NEAR(c.baseline_m(), 0.11, 0.005);  // about 11 cm
    EXPECT_GT(c.fx(), 300);
}

TEST(Calibration, TriangulationIsTheRectifiedFormula) {
    auto c = StereoCalibration::rectified({640, 480}, 500, 500, 319.5, 239.5, 0.12);
    Eigen::Vector3d p = c.triangulate(419.5, 289.5, 359.5);  // disparity 60 px
    EXPECT_NEAR(p.z(), 500 * 0.12 / 60, 1e-12);
    EXPECT_NEAR(p.x(), 100 * p.z() / 500, 1e-12);
    EXPECT_NEAR(p.y(), 50 * p.z() / 500, 1e-12);
    EXPECT_TRUE(std::isnan(c.triangulate(100, 100, 100).z()));  // zero disparity
    EXPECT_TRUE(std::isnan(c.triangulate(100, 100, 120).z()));  // negative disparity
}

TEST(Calibration, BadFilesAreRefusedByName) {
    auto dir = scratchDir("bad");
    auto expectError = [](const std::string& path, const std::string& fragment) {
        try {
            StereoCalibration::load(path, {640, 480});
            ADD_FAILURE() << "accepted " << path;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
        }
    };
    expectError((dir / "missing.yml").string(), "not found");
    writeText(dir / "garbage.yml", "%YAML:1.0\nM1: [this is : not {a matrix\n");
    expectError((dir / "garbage.yml").string(), "");
    writeText(dir / "mb.txt", "cam0=[1 2 3]\ncam1=[1 0 1; 0 1 1; 0 0 1]\nbaseline=1\nwidth=10\nheight=10\n");
    expectError((dir / "mb.txt").string(), "3x3");
    {
        cv::FileStorage f((dir / "vertical.yml").string(), cv::FileStorage::WRITE);
        cv::Mat M = (cv::Mat_<double>(3, 3) << 500, 0, 320, 0, 500, 240, 0, 0, 1);
        f << "M1" << M << "M2" << M << "R" << cv::Mat::eye(3, 3, CV_64F) << "T" << (cv::Mat_<double>(3, 1) << 0, -0.1, 0);
    }
    expectError((dir / "vertical.yml").string(), "vertical");
    {
        cv::FileStorage f((dir / "zero.yml").string(), cv::FileStorage::WRITE);
        cv::Mat M = (cv::Mat_<double>(3, 3) << 500, 0, 320, 0, 500, 240, 0, 0, 1);
        f << "M1" << M << "M2" << M << "R" << cv::Mat::eye(3, 3, CV_64F) << "T" << cv::Mat::zeros(3, 1, CV_64F);
    }
    expectError((dir / "zero.yml").string(), "baseline is zero");
    {
        cv::FileStorage f((dir / "norot.yml").string(), cv::FileStorage::WRITE);
        cv::Mat M = (cv::Mat_<double>(3, 3) << 500, 0, 320, 0, 500, 240, 0, 0, 1);
        f << "M1" << M << "M2" << M << "R" << cv::Mat::eye(3, 3, CV_64F) * 2 << "T" << (cv::Mat_<double>(3, 1) << -0.1, 0, 0);
    }
    expectError((dir / "norot.yml").string(), "rotation");
}
