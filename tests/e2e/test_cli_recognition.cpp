// learn-image, recognize, experiment fig8 and compare end to end: real images from
// ../shared/data/recognition (skipped without them), simulated stereo scenes, and bad input.
#include "cli_runner.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

using namespace heft::test;
namespace fs = std::filesystem;

namespace {

struct Point {
    double x, y;
};

Point apply(const nlohmann::json& H, double x, double y) {
    double w = H[2][0].get<double>() * x + H[2][1].get<double>() * y + H[2][2].get<double>();
    return {(H[0][0].get<double>() * x + H[0][1].get<double>() * y + H[0][2].get<double>()) / w,
            (H[1][0].get<double>() * x + H[1][1].get<double>() * y + H[1][2].get<double>()) / w};
}

// The Oxford ground truth graf1 -> graf3, read from H1to3p.xml's numbers.
nlohmann::json grafTruth() {
    std::ifstream in(shared("recognition/H1to3p.xml"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto at = text.find("<data>") + 6;
    std::istringstream nums(text.substr(at));
    nlohmann::json H = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) {
        nlohmann::json row = nlohmann::json::array();
        for (int c = 0; c < 3; ++c) {
            double v;
            nums >> v;
            row.push_back(v);
        }
        H.push_back(row);
    }
    return H;
}

}  // namespace

TEST(CliRecognition, LearnsTheBoxAndFindsItInClutter) {
    HEFT_SKIP_WITHOUT("recognition/box.png");
    auto dir = scratch("box");
    auto db = (dir / "objects.heftdb").string();
    auto l = runHeft({"learn-image", "--db", db, "--name", "box", "--image", shared("recognition/box.png").string()});
    ASSERT_EQ(l.exitCode, 0) << l.err;
    auto out = dir / "r.json";
    auto r = runHeft({"recognize", "--db", db, "--image", shared("recognition/box_in_scene.png").string(), "--json",
                      out.string(), "--draw", (dir / "r.png").string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(out);
    ASSERT_EQ(j["detections"].size(), 1u) << j.dump();
    const auto& d = j["detections"][0];
    EXPECT_EQ(d["object"], "box");
    EXPECT_GE(d["inliers"].get<int>(), 40);
    // The box's corners in box_in_scene.png, read off the image by hand.
    const Point truth[4] = {{119, 161}, {285, 175}, {268, 299}, {90, 272}};
    for (int k = 0; k < 4; ++k) {
        double dx = d["corners"][k][0].get<double>() - truth[k].x, dy = d["corners"][k][1].get<double>() - truth[k].y;
        EXPECT_LT(std::hypot(dx, dy), 12.0) << "corner " << k;
    }
    EXPECT_TRUE(fs::exists(dir / "r.png"));
}

// graf1 -> graf3: the accepted matches against the Oxford ground-truth homography.
TEST(CliRecognition, GraffitiHomographyAgainstTheGroundTruth) {
    HEFT_SKIP_WITHOUT("recognition/graf1.png");
    auto dir = scratch("graf");
    auto db = (dir / "objects.heftdb").string();
    // Every feature of the reference (learn.max_features=0), as the criteria were set; the
    // default cap is checked after.
    ASSERT_EQ(runHeft({"learn-image", "--db", db, "--name", "graf", "--image", shared("recognition/graf1.png").string(),
                       "--set", "learn.max_features=0"})
                  .exitCode,
              0);
    auto out = dir / "r.json";
    auto r = runHeft({"recognize", "--db", db, "--image", shared("recognition/graf3.png").string(), "--json", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(out);
    ASSERT_EQ(j["detections"].size(), 1u);
    const auto& d = j["detections"][0];
    nlohmann::json G = grafTruth();
    int agree = 0;
    for (const auto& m : d["inlier_matches"]) {
        Point p = apply(G, m[0], m[1]);
        if (std::hypot(p.x - m[2].get<double>(), p.y - m[3].get<double>()) < 3.0) ++agree;
    }
    double fraction = double(agree) / double(d["inlier_matches"].size());
    double sum = 0;
    int n = 0;
    for (int x = 0; x < 800; x += 20)
        for (int y = 0; y < 640; y += 20, ++n) {
            Point a = apply(d["homography"], x, y), b = apply(G, x, y);
            sum += std::hypot(a.x - b.x, a.y - b.y);
        }
    std::cout << "[ graf ] " << d["inliers"] << " inliers, " << fraction << " agree with the truth within 3 px, "
              << "mean homography error " << sum / n << " px\n";
    // The criteria; a plain ratio test with RANSAC at 3 px gives about 71% and 2.0 px here.
    EXPECT_GE(d["inliers"].get<int>(), 300);
    EXPECT_GE(fraction, 0.90);
    EXPECT_LT(sum / n, 1.5);

    // With the default cap (learn.max_features, 500 of graf1's features): fewer inliers, the same
    // homography within the same bounds.
    auto capped = (dir / "capped.heftdb").string();
    ASSERT_EQ(runHeft({"learn-image", "--db", capped, "--name", "graf", "--image", shared("recognition/graf1.png").string()}).exitCode, 0);
    ASSERT_EQ(runHeft({"recognize", "--db", capped, "--image", shared("recognition/graf3.png").string(), "--json", out.string()}).exitCode, 0);
    auto c = readJson(out);
    ASSERT_EQ(c["detections"].size(), 1u);
    double cappedSum = 0;
    for (int x = 0; x < 800; x += 20)
        for (int y = 0; y < 640; y += 20) {
            Point a = apply(c["detections"][0]["homography"], x, y), b = apply(G, x, y);
            cappedSum += std::hypot(a.x - b.x, a.y - b.y);
        }
    std::cout << "[ graf, capped ] " << c["detections"][0]["inliers"] << " inliers, mean homography error " << cappedSum / n << " px\n";
    EXPECT_GE(c["detections"][0]["inliers"].get<int>(), 60);
    EXPECT_LT(cappedSum / n, 1.5);
}

TEST(CliRecognition, BadInputIsAClearError) {
    HEFT_SKIP_WITHOUT("recognition/box.png");
    auto dir = scratch("recog-bad");
    auto db = (dir / "objects.heftdb").string();
    auto missing = runHeft({"learn-image", "--db", db, "--name", "x", "--image", (dir / "nope.png").string()});
    EXPECT_EQ(missing.exitCode, 2);
    EXPECT_NE(missing.err.find("nope.png"), std::string::npos) << missing.err;
    EXPECT_FALSE(fs::exists(db));  // nothing created for a refused command
    std::ofstream(dir / "mask.pgm") << "P5\n4 4\n255\n" << std::string(16, '\xff');
    auto mask = runHeft({"learn-image", "--db", db, "--name", "x", "--image", shared("recognition/box.png").string(),
                         "--mask", (dir / "mask.pgm").string()});
    EXPECT_EQ(mask.exitCode, 2);
    EXPECT_NE(mask.err.find("the mask is 4x4"), std::string::npos) << mask.err;
    auto nodb = runHeft({"recognize", "--db", (dir / "other.heftdb").string(), "--image",
                         shared("recognition/box.png").string(), "--json", (dir / "r.json").string()});
    EXPECT_EQ(nodb.exitCode, 2);
    EXPECT_NE(nodb.err.find("no such database"), std::string::npos) << nodb.err;
}

// A small Figure 8 (2 objects, 6 snapshots, 3 scenes each), then `heft compare` on the databases
// and test set it wrote: the same numbers, and a stereo `recognize` on one of its scenes.
TEST(CliRecognition, Fig8SmallAndCompareAgree) {
    auto dir = scratch("fig8");
    auto json = dir / "fig8.json";
    std::vector<std::string> cmd{"experiment", "fig8", "--objects", "2", "--snapshots", "6", "--scenes", "3",
                                 "--mode", "improved", "--json", json.string(), "--out", (dir / "dbs").string()};
    if (fs::exists(shared("textures"))) cmd.insert(cmd.end(), {"--textures", shared("textures").string()});
    auto r = runHeft(cmd);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(json);
    ASSERT_EQ(j["auto"].size(), 6u);
    EXPECT_EQ(j["test_images"], 6);
    double first = j["auto"][0]["detected"], last = j["auto"][5]["detected"];
    EXPECT_GT(last, first) << "more snapshots should recognise more";
    EXPECT_GT(last, 0.15);
    EXPECT_LT(j["auto"][5]["false"].get<double>(), 0.01);
    // The recognizer's answer takes in every ratio-test match no pose disputes, and adds to them.
    EXPECT_GE(last, j["auto"][5]["ratio_only"]["detected"].get<double>() - 1e-9);
    EXPECT_GT(j["manual"]["detected"].get<double>(), 0.15);
    EXPECT_LE(j["auto"][5]["ci95"][0].get<double>(), last);
    EXPECT_GE(j["auto"][5]["ci95"][1].get<double>(), last);

    auto cjson = dir / "compare.json";
    auto c = runHeft({"compare", "--db", (dir / "dbs/auto.heftdb").string(), "--db", (dir / "dbs/manual.heftdb").string(),
                      "--testset", (dir / "dbs/testset.heftdb").string(), "--json", cjson.string(), "--csv",
                      (dir / "compare.csv").string(), "--mode", "improved", "--matches", (dir / "matches.csv").string()});
    ASSERT_EQ(c.exitCode, 0) << c.err;
    auto cj = readJson(cjson);
    ASSERT_EQ(cj["databases"].size(), 2u);
    EXPECT_NEAR(cj["databases"][0]["detected"].get<double>(), last, 1e-9);
    EXPECT_NEAR(cj["databases"][0]["false"].get<double>(), j["auto"][5]["false"].get<double>(), 1e-9);
    EXPECT_NEAR(cj["databases"][1]["detected"].get<double>(), j["manual"]["detected"].get<double>(), 1e-9);
    EXPECT_TRUE(fs::exists(dir / "compare.csv"));
    {  // one row per scene feature of every test image, for each database
        std::ifstream m(dir / "matches.csv");
        std::string line;
        std::getline(m, line);
        EXPECT_EQ(line.rfind("database,image,feature,", 0), 0u) << line;
        size_t rows = 0;
        while (std::getline(m, line)) ++rows;
        int features = cj["databases"][0]["object_features"].get<int>() + cj["databases"][0]["background_features"].get<int>();
        EXPECT_EQ(rows, 2 * size_t(features));
    }
    EXPECT_EQ(runHeft({"db", "check", (dir / "dbs/auto.heftdb").string()}).exitCode, 0);

    // The test set's labels as PNG masks + JSON, imported into a copy, agree with the original at
    // every feature; a mask of the wrong size is refused and leaves the copy as it was.
    auto testset = (dir / "dbs/testset.heftdb").string(), copy = (dir / "copy.heftdb").string();
    ASSERT_EQ(runHeft({"labels", "export", "--db", testset, "--out", (dir / "labels").string()}).exitCode, 0);
    fs::copy_file(testset, copy);
    ASSERT_EQ(runHeft({"labels", "import", "--db", copy, "--dir", (dir / "labels").string()}).exitCode, 0);
    auto agree = runHeft({"labels", "agree", "--db", copy, "--truth", testset, "--json", (dir / "agree.json").string()});
    ASSERT_EQ(agree.exitCode, 0) << agree.err;
    EXPECT_DOUBLE_EQ(readJson(dir / "agree.json")["agreement"].get<double>(), 1.0);
    fs::path mask;
    for (const auto& e : fs::directory_iterator(dir / "labels"))
        if (e.path().extension() == ".png" && (mask.empty() || e.path() < mask)) mask = e.path();
    cv::imwrite(mask.string(), cv::Mat(5, 7, CV_8U, cv::Scalar(0)));
    auto bad = runHeft({"labels", "import", "--db", copy, "--dir", (dir / "labels").string()});
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.err.find("7x5"), std::string::npos) << bad.err;
    auto again = runHeft({"labels", "agree", "--db", copy, "--truth", testset, "--json", (dir / "agree2.json").string()});
    EXPECT_DOUBLE_EQ(readJson(dir / "agree2.json")["agreement"].get<double>(), 1.0);

    // Stereo recognition of the first object held by the default rig: detected, with a pose.
    std::vector<std::string> rec{"sim-record", "--frames", "1", "--out", (dir / "rec").string()};
    if (fs::exists(shared("textures"))) rec.insert(rec.end(), {"--textures", shared("textures").string()});
    ASSERT_EQ(runHeft(rec).exitCode, 0);
    fs::path left = fs::directory_iterator(dir / "rec/left")->path();
    auto sj = dir / "stereo.json";
    auto s = runHeft({"recognize", "--db", (dir / "dbs/auto.heftdb").string(), "--left", left.string(), "--right",
                      (dir / "rec/right" / left.filename()).string(), "--calib", (dir / "rec/calib.yml").string(),
                      "--json", sj.string(), "--mode", "improved"});
    ASSERT_EQ(s.exitCode, 0) << s.err;
    auto stereo = readJson(sj);
    ASSERT_GE(stereo["detections"].size(), 1u) << stereo.dump(1);
    EXPECT_EQ(stereo["detections"][0]["object"], "cube 0");
    ASSERT_TRUE(stereo["detections"][0].contains("pose"));
    double z = stereo["detections"][0]["pose"]["position_m"][2];
    EXPECT_GT(z, 0.4);
    EXPECT_LT(z, 1.2);

    // One database only, or a test set that is not a database: clear errors.
    auto one = runHeft({"compare", "--db", (dir / "dbs/auto.heftdb").string(), "--testset",
                        (dir / "dbs/testset.heftdb").string(), "--json", cjson.string()});
    EXPECT_EQ(one.exitCode, 2);
    EXPECT_NE(one.err.find("two databases"), std::string::npos) << one.err;
}
