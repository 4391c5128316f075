// Scoring databases on a test set: a test image that is one of a database's own snapshots is found
// (its score would be optimistic), a different image of the same size is not.
#include "core/db/object_database.h"
#include "core/recog/comparison.h"
#include "test_support.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>

using namespace heft;
namespace fs = std::filesystem;

namespace {

cv::Mat texturedImage(unsigned seed) {
    cv::Mat noise(480, 640, CV_8UC3);
    cv::RNG rng(seed);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
    cv::GaussianBlur(noise, noise, cv::Size(0, 0), 3);
    return noise;
}

}  // namespace

TEST(Comparison, FindsTestImagesTheDatabaseWasTaughtFrom) {
    const fs::path dir = test::scratchDir("comparison");
    const std::string taughtPath = (dir / "taught.heftdb").string(), testsetPath = (dir / "testset.heftdb").string();
    for (const auto& p : {taughtPath, testsetPath}) fs::remove(p);
    const cv::Mat seen = texturedImage(1), unseen = texturedImage(2);
    {
        db::ObjectDatabase taught(taughtPath, db::ObjectDatabase::Access::ReadWrite);
        int64_t s = taught.beginSession(SessionKind::ObjectTeaching, "mug", "test", "{}");
        Snapshot snap;
        snap.imageSize = seen.size();
        cv::imencode(".jpg", seen, snap.imageJpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
        taught.addSnapshot(s, snap);
        taught.endSession(s, 1, 15, db::ObjectDatabase::OtherSessions::Replace);
        db::ObjectDatabase testset(testsetPath, db::ObjectDatabase::Access::ReadWrite);
        for (const auto& [name, image] : {std::pair{"snapshot of mug", seen}, std::pair{"new scene", unseen}}) {
            db::TestImage t;
            t.name = name, t.source = "test", t.left = image;
            testset.addTestImage(t);
        }
    }
    db::ObjectDatabase taught(taughtPath, db::ObjectDatabase::Access::ReadOnly);
    EXPECT_EQ(testImagesTaughtFrom(taught, testsetPath), std::vector<std::string>{"snapshot of mug"});
}
