// heft learn-image --images DIR (issue 44): a folder learned in one process, a mask beside an
// image used, bad entries refused by name while the others are learned, the recognition index
// written once and then opened by recognize.
#include "cli_runner.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <set>

using namespace heft::test;
namespace fs = std::filesystem;

TEST(CliLearnImages, AFolderIsLearnedAndItsBadImagesNamed) {
    HEFT_SKIP_WITHOUT("recognition/museum/models/bbdd_00048.jpg");
    const fs::path dir = scratch("learn-images"), images = dir / "models";
    fs::create_directories(images);
    const fs::path models = shared("recognition/museum/models");
    for (const char* m : {"bbdd_00048", "bbdd_00251", "bbdd_00032", "bbdd_00252"})
        fs::copy_file(models / (std::string(m) + ".jpg"), images / (std::string(m) + ".jpg"));
    // A mask beside one image: its inner part only.
    const cv::Mat picture = cv::imread((images / "bbdd_00032.jpg").string());
    cv::Mat mask = cv::Mat::zeros(picture.size(), CV_8U);
    mask(cv::Rect(picture.cols / 4, picture.rows / 4, picture.cols / 2, picture.rows / 2)) = 255;
    ASSERT_TRUE(cv::imwrite((images / "bbdd_00032.mask.png").string(), mask));
    ASSERT_TRUE(cv::imwrite((images / "orphan.mask.png").string(), mask));
    // A JPEG cut short, a text file, an image without texture.
    const std::string whole = readText(models / "bbdd_00182.jpg");
    std::ofstream(images / "cut.jpg", std::ios::binary) << whole.substr(0, whole.size() / 3);
    std::ofstream(images / "notes.txt") << "not an image";
    ASSERT_TRUE(cv::imwrite((images / "flat.png").string(), cv::Mat(80, 80, CV_8UC3, cv::Scalar(128, 128, 128))));

    const std::string db = (dir / "museum.heftdb").string();
    // Every feature (learn.max_features=0): enough of them for a KD-tree index rather than a linear search.
    auto r = runHeft({"learn-image", "--db", db, "--images", images.string(), "--chunk", "2", "--json", (dir / "l.json").string(),
                      "--set", "learn.max_features=0"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto j = readJson(dir / "l.json");
    std::set<std::string> learned, refused;
    for (const auto& l : j["learned"]) learned.insert(l["name"].get<std::string>());
    for (const auto& f : j["refused"]) refused.insert(fs::path(f["file"].get<std::string>()).filename().string());
    EXPECT_EQ(learned, (std::set<std::string>{"bbdd_00032", "bbdd_00048", "bbdd_00251", "bbdd_00252"}));
    EXPECT_EQ(refused, (std::set<std::string>{"cut.jpg", "notes.txt", "orphan.mask.png", "flat.png"}));
    for (const auto& l : j["learned"])
        if (l["name"] == "bbdd_00032") {
            EXPECT_EQ(fs::path(l["mask"].get<std::string>()).filename(), "bbdd_00032.mask.png");
        }
    for (const char* named : {"cut.jpg", "notes.txt", "orphan.mask.png", "flat.png"})
        EXPECT_NE(r.err.find(named), std::string::npos) << named << " was not named: " << r.err;
    EXPECT_EQ(j["objects_in_database"], 4);
    EXPECT_TRUE(fs::exists(db + ".hnsw")) << "the index was not written";
    EXPECT_TRUE(fs::exists(db + ".features")) << "the feature store was not written";
    auto check = runHeft({"db", "check", db});
    EXPECT_EQ(check.exitCode, 0) << check.out << check.err;
    EXPECT_NE(check.out.find(".features: ok"), std::string::npos) << check.out;

    // recognize opens the index written by the batch, and finds the paintings.
    fs::create_directories(dir / "photos");
    fs::copy_file(shared("recognition/museum/queries/00002.jpg"), dir / "photos" / "00002.jpg");
    auto found = runHeft({"recognize", "--db", db, "--images", (dir / "photos").string(), "--json", (dir / "r.json").string()});
    ASSERT_EQ(found.exitCode, 0) << found.err;
    const auto rec = readJson(dir / "r.json");
    EXPECT_EQ(rec["index_source"], "loaded");
    EXPECT_EQ(rec["feature_store"], "loaded") << "the features were read from the database again";
    std::set<std::string> detected;
    for (const auto& d : rec["images"][0]["detections"]) detected.insert(d["object"].get<std::string>());
    EXPECT_TRUE(detected.count("bbdd_00048")) << rec["images"][0].dump().substr(0, 500);

    // A descriptor byte of the store changed (not checked on open): db check finds it.
    {
        std::fstream store(db + ".features", std::ios::in | std::ios::out | std::ios::binary);
        store.seekp(64 + 1000);
        store.put('\x7f');
    }
    auto damaged = runHeft({"db", "check", db});
    EXPECT_EQ(damaged.exitCode, 0) << "the database itself is whole";
    EXPECT_NE(damaged.err.find("descriptors section was altered (remove it"), std::string::npos) << damaged.err;

    // Again without --replace: every image is refused as taught, nothing changes (exit 2).
    auto again = runHeft({"learn-image", "--db", db, "--images", images.string()});
    EXPECT_EQ(again.exitCode, 2);
    EXPECT_NE(again.err.find("already holds an object named 'bbdd_00048'"), std::string::npos) << again.err;
    EXPECT_NE(again.err.find("no image was learned"), std::string::npos) << again.err;
    // Bad options.
    auto chunk = runHeft({"learn-image", "--db", db, "--images", images.string(), "--chunk", "0"});
    EXPECT_EQ(chunk.exitCode, 2);
    EXPECT_NE(chunk.err.find("--chunk"), std::string::npos) << chunk.err;
    auto both = runHeft({"learn-image", "--db", db, "--images", images.string(), "--image", (images / "flat.png").string()});
    EXPECT_EQ(both.exitCode, 2);
    auto missing = runHeft({"learn-image", "--db", db, "--images", (dir / "nope").string()});
    EXPECT_EQ(missing.exitCode, 2);
    EXPECT_NE(missing.err.find("not a folder of images"), std::string::npos) << missing.err;
}
