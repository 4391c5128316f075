// Scoring databases on a test set: a test image that is one of a database's own snapshots is found
// (its score would be optimistic), a different image or the same scene with a part changed is not.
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
    cv::normalize(noise, noise, 0, 255, cv::NORM_MINMAX);  // a contrast like a real scene's
    return noise;
}

}  // namespace

TEST(Comparison, FindsTestImagesTheDatabaseWasTaughtFrom) {
    const fs::path dir = test::scratchDir("comparison");
    const std::string taughtPath = (dir / "taught.heftdb").string(), testsetPath = (dir / "testset.heftdb").string();
    for (const auto& p : {taughtPath, testsetPath}) fs::remove(p);
    const cv::Mat seen = texturedImage(1), unseen = texturedImage(2);
    // The same scene with something moved in 2% of it: another frame, not the snapshot.
    cv::Mat moved = seen.clone();
    unseen(cv::Rect(100, 100, 80, 76)).copyTo(moved(cv::Rect(100, 100, 80, 76)));
    {
        db::ObjectDatabase taught(taughtPath, db::ObjectDatabase::Access::ReadWrite);
        int64_t s = taught.beginSession(SessionKind::ObjectTeaching, "mug", "test", "{}");
        Snapshot snap;
        snap.imageSize = seen.size();
        cv::imencode(".jpg", seen, snap.imageJpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
        taught.addSnapshot(s, snap);
        taught.endSession(s, 1, 15, db::ObjectDatabase::OtherSessions::Replace);
        db::ObjectDatabase testset(testsetPath, db::ObjectDatabase::Access::ReadWrite);
        for (const auto& [name, image] : {std::pair{"snapshot of mug", seen}, std::pair{"new scene", unseen}, std::pair{"mug moved", moved}}) {
            db::TestImage t;
            t.name = name, t.source = "test", t.left = image;
            t.labels = cv::Mat(image.size(), CV_8U, cv::Scalar(0));  // scored images are labelled
            t.classes[0] = db::LabelClass{"background", ""};
            testset.addTestImage(t);
        }
    }
    {
        // An unlabelled copy of the snapshot is not scored, so not warned of.
        db::ObjectDatabase testset(testsetPath, db::ObjectDatabase::Access::ReadWrite);
        db::TestImage t;
        t.name = "unlabelled copy", t.source = "test", t.left = seen;
        testset.addTestImage(t);
    }
    db::ObjectDatabase taught(taughtPath, db::ObjectDatabase::Access::ReadOnly);
    auto images = db::ObjectDatabase(testsetPath, db::ObjectDatabase::Access::ReadOnly).testImages(true);
    EXPECT_EQ(testImagesTaughtFrom(taught, images), std::vector<std::string>{"snapshot of mug"});
}
