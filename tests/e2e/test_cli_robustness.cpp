// What a file, a corrupted database or a stray argument can do to Heft (issue 19): each case a
// clear message naming the file or option, exit 2 (or a non-zero check), and nothing stored changed.
#include "cli_expect.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sqlite3.h>

#include <fstream>
#include <functional>

using namespace heft::test;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {




// A database with one image object, and its export.
fs::path imageDatabase(const fs::path& dir) {
    auto db = dir / "objects.heftdb";
    // Every feature (learn.max_features=0): the export must outgrow the full-disk test's limit.
    auto r = runHeft({"learn-image", "--db", db.string(), "--name", "board", "--image", shared("textures/board.jpg").string(),
                      "--set", "learn.max_features=0"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return db;
}

// An OpenCV stereo calibration of a raw pair: image size, focal length f at the centre, R as given.
std::string rawCalibration(int width, int height, double f, const std::string& R) {
    auto matrix = [](const char* name, int rows, int cols, const std::string& data) {
        return std::string(name) + ": !!opencv-matrix\n   rows: " + std::to_string(rows) + "\n   cols: " + std::to_string(cols) +
               "\n   dt: d\n   data: [ " + data + " ]\n";
    };
    std::string K = std::to_string(f) + ", 0., " + std::to_string(width / 2) + ", 0., " + std::to_string(f) + ", " +
                    std::to_string(height / 2) + ", 0., 0., 1.";
    return "%YAML:1.0\n---\nimage_width: " + std::to_string(width) + "\nimage_height: " + std::to_string(height) + "\n" +
           matrix("M1", 3, 3, K) + matrix("D1", 1, 5, "-0.1, 0., 0., 0., 0.") + matrix("M2", 3, 3, K) +
           matrix("D2", 1, 5, "-0.1, 0., 0., 0., 0.") + matrix("R", 3, 3, R) + matrix("T", 3, 1, "-0.1, 0., 0.");
}

}  // namespace

TEST(CliRobustness, StrayArgumentsNegativeCountsAndBadPortsAreRefused) {
    EXPECT_TRUE(refused(runHeft({"params", "extra"}), "unexpected argument 'extra'"));
    EXPECT_TRUE(refused(runHeft({"sim-record", "--frames", "-1", "--out", (scratch("unused") / "never").string()}), "--frames"));
    EXPECT_TRUE(refused(runHeft({"arm-server", "--port", "70000"}), "--port"));
    EXPECT_TRUE(refused(runHeft({"arm-server", "--port", "-1"}), "--port"));
}

TEST(CliRobustness, OutputsThatCannotBeWrittenAreErrors) {
    auto dir = scratch("robust-out");
    EXPECT_TRUE(refused(runHeft({"params", "--json", "/dev/full"}), "/dev/full"));
    EXPECT_TRUE(refused(runHeft({"params", "--json", dir.string()}), "not a regular file"));
    // A symlink is written through: the link stays, its target gets the document.
    std::ofstream(dir / "target.json") << "old";
    fs::create_symlink(dir / "target.json", dir / "link.json");
    ASSERT_EQ(runHeft({"params", "--json", (dir / "link.json").string()}).exitCode, 0);
    EXPECT_TRUE(fs::is_symlink(dir / "link.json"));
    EXPECT_NO_THROW(readJson(dir / "target.json"));
}

TEST(CliRobustness, AFullDiskDuringExportKeepsTheOldFileAndLeavesNoTemporary) {
    HEFT_SKIP_WITHOUT("textures/board.jpg");
    auto dir = scratch("robust-full");
    auto db = imageDatabase(dir);
    auto out = dir / "out" / "export.json";
    fs::create_directories(out.parent_path());
    std::ofstream(out) << "the previous export";
    // A file-size limit fails write() as a full disk does (SIGXFSZ ignored, inherited through exec).
    // 2 MiB: above the database (SQLite's reads and its shared memory), below the export.
    std::string cmd = "trap '' XFSZ; ulimit -f 4096; exec " + std::string(HEFT_EXECUTABLE) + " db export " + db.string() +
                      " --json " + out.string() + " 2>" + (dir / "err.txt").string();
    int rc = std::system(("sh -c \"" + cmd + "\"").c_str());
    EXPECT_EQ(WEXITSTATUS(rc), 2);
    EXPECT_NE(bytesOf(dir / "err.txt").find(out.string()), std::string::npos) << bytesOf(dir / "err.txt");
    EXPECT_EQ(bytesOf(out), "the previous export");
    size_t files = 0;
    for ([[maybe_unused]] auto& e : fs::directory_iterator(out.parent_path())) ++files;
    EXPECT_EQ(files, 1u) << "a temporary was left behind";
}

TEST(CliRobustness, ImportRefusesMalformedAndInvalidRowsWithoutWriting) {
    HEFT_SKIP_WITHOUT("textures/board.jpg");
    auto dir = scratch("robust-import");
    auto db = imageDatabase(dir);
    auto exported = dir / "e.json";
    ASSERT_EQ(runHeft({"db", "export", db.string(), "--json", exported.string()}).exitCode, 0);
    const json good = readJson(exported);
    auto target = dir / "target.heftdb";
    ASSERT_EQ(runHeft({"db", "import", target.string(), "--json", exported.string()}).exitCode, 0);
    const std::string before = bytesOf(target);
    struct Case {
        const char* what;
        std::function<void(json&)> edit;
        const char* expect;
    } cases[] = {
        {"image_size []", [](json& j) { j["sessions"][0]["snapshots"][0]["image_size"] = json::array(); }, "image_size"},
        {"left []", [](json& j) { j["sessions"][0]["snapshots"][0]["features"][0]["left"] = json::array(); }, "\"left\""},
        {"right []", [](json& j) { j["sessions"][0]["snapshots"][0]["features"][0]["right"] = json::array(); }, "\"right\""},
        {"position_m []", [](json& j) { j["sessions"][0]["snapshots"][0]["features"][0]["position_m"] = json::array(); },
         "position_m"},
        {"ended before started", [](json& j) { j["sessions"][0]["ended"] = "1999-01-01T00:00:00Z"; }, "ends before it starts"},
        {"negative snapshot number", [](json& j) { j["sessions"][0]["snapshots"][0]["number"] = -3; }, "snapshot -3"},
        {"image features as stereo", [](json& j) { j["sessions"][0]["kind"] = "object_teaching"; }, "3D position"},
        {"unknown kind", [](json& j) { j["sessions"][0]["kind"] = "spaceship"; }, "spaceship"},
        {"format as text", [](json& j) { j["heft_database"] = "one"; }, "heft_database"},
    };
    for (const auto& c : cases) {
        json j = good;
        c.edit(j);
        auto bad = dir / "bad.json";
        std::ofstream(bad) << j.dump();
        auto r = runHeft({"db", "import", target.string(), "--json", bad.string()});
        EXPECT_TRUE(refused(r, c.expect)) << c.what;
        EXPECT_NE(r.err.find("bad.json"), std::string::npos) << c.what << ": " << r.err;
        EXPECT_EQ(bytesOf(target), before) << c.what << ": the database changed";
    }
}

// Test images in an export that db check would reject: a label mask of another size, a right
// image of another size than the left, a label class of an unknown kind. Import refuses each,
// naming the file, and the database is unchanged.
TEST(CliRobustness, ImportRefusesTestImageRowsThatDbCheckWouldReject) {
    auto dir = scratch("robust-import-images");
    cv::Mat big(48, 64, CV_8UC3), small(24, 32, CV_8UC3);
    cv::randu(big, 0, 255), cv::randu(small, 0, 255);
    cv::imwrite((dir / "a.png").string(), big), cv::imwrite((dir / "b.png").string(), small);
    auto testset = dir / "testset.heftdb";
    for (const char* name : {"a", "b"})
        ASSERT_EQ(runHeft({"labels", "add", "--db", testset.string(), "--image", (dir / (std::string(name) + ".png")).string()}).exitCode, 0);
    fs::create_directories(dir / "labels");
    cv::Mat mask(48, 64, CV_8U, cv::Scalar(0));
    mask(cv::Rect(10, 10, 20, 20)).setTo(2);
    cv::imwrite((dir / "labels" / "a.png").string(), mask);
    std::ofstream(dir / "labels" / "a.json") << R"({"image": "a", "mask": "a.png", "width": 64, "height": 48, "labelled_by": "test",
        "classes": {"0": {"kind": "background"}, "2": {"kind": "object", "object": "mug"}}})";
    auto labelled = runHeft({"labels", "import", "--db", testset.string(), "--dir", (dir / "labels").string()});
    ASSERT_EQ(labelled.exitCode, 0) << labelled.err;
    auto exported = dir / "e.json";
    ASSERT_EQ(runHeft({"db", "export", testset.string(), "--json", exported.string()}).exitCode, 0);
    const json good = readJson(exported);
    ASSERT_EQ(good["test_images"].size(), 2u);
    auto target = dir / "target.heftdb";
    ASSERT_EQ(runHeft({"db", "import", target.string(), "--json", exported.string()}).exitCode, 0);
    const std::string before = bytesOf(target);
    auto entry = [](json& j, const std::string& name) -> json& {
        for (auto& t : j["test_images"])
            if (t["name"] == name) return t;
        throw std::runtime_error("no test image " + name);
    };
    struct Case {
        const char* what;
        std::function<void(json&)> edit;
        const char* expect;
    } cases[] = {
        {"label mask of another size", [&](json& j) { entry(j, "a")["labels_png"] = entry(j, "b")["left_png"]; }, "label mask"},
        {"right image of another size", [&](json& j) { entry(j, "a")["right_png"] = entry(j, "b")["left_png"]; }, "right image"},
        {"class kind spaceship", [&](json& j) { entry(j, "a")["classes"]["2"]["kind"] = "spaceship"; }, "unknown kind"},
    };
    for (const auto& c : cases) {
        json j = good;
        c.edit(j);
        auto bad = dir / "bad.json";
        std::ofstream(bad) << j.dump();
        auto r = runHeft({"db", "import", target.string(), "--json", bad.string()});
        EXPECT_TRUE(refused(r, c.expect)) << c.what;
        EXPECT_NE(r.err.find("bad.json"), std::string::npos) << c.what << ": " << r.err;
        EXPECT_EQ(bytesOf(target), before) << c.what << ": the database changed";
    }
}

TEST(CliRobustness, DbCheckSeesCorruptBlobsAndReadersRefuseThem) {
    HEFT_SKIP_WITHOUT("textures/board.jpg");
    auto dir = scratch("robust-check");
    auto db = imageDatabase(dir);
    ASSERT_EQ(runHeft({"db", "check", db.string()}).exitCode, 0);
    auto corrupt = [&](const std::string& name, const std::string& update) {
        auto copy = dir / name;
        fs::copy_file(db, copy);
        sql(copy, "PRAGMA ignore_check_constraints = ON; " + update);
        return copy;
    };
    auto shortDescriptor = corrupt("short.heftdb", "UPDATE features SET descriptor = x'0102' WHERE id = (SELECT min(id) FROM features);");
    auto badParams = corrupt("params.heftdb", "UPDATE sessions SET parameters = '{not json';");
    auto badImage = corrupt("image.heftdb", "INSERT OR REPLACE INTO snapshot_images(snapshot_id, jpeg) VALUES((SELECT min(id) FROM "
                                            "snapshots), x'00112233');");
    for (const auto& [file, expect] : std::vector<std::pair<fs::path, std::string>>{
             {shortDescriptor, "descriptor blob"}, {badParams, "not JSON"}, {badImage, "does not decode"}}) {
        auto r = runHeft({"db", "check", file.string()});
        EXPECT_NE(r.exitCode, 0) << file;
        EXPECT_NE(r.err.find(expect), std::string::npos) << file << ": " << r.err;
    }
    auto r = runHeft({"db", "export", shortDescriptor.string(), "--json", (dir / "x.json").string()});
    EXPECT_TRUE(refused(r, "short.heftdb"));
    EXPECT_FALSE(fs::exists(dir / "x.json"));
    r = runHeft({"recognize", "--db", shortDescriptor.string(), "--image", shared("textures/board.jpg").string(), "--json",
                 (dir / "r.json").string()});
    EXPECT_TRUE(refused(r, "short.heftdb"));
    r = runHeft({"db", "merge", (dir / "merged.heftdb").string(), shortDescriptor.string()});
    EXPECT_TRUE(refused(r, "short.heftdb"));
    // A learned image that does not decode only leaves that view out of the layout check.
    r = runHeft({"recognize", "--db", badImage.string(), "--image", shared("textures/board.jpg").string(), "--json",
                 (dir / "r.json").string()});
    EXPECT_EQ(r.exitCode, 0) << r.err;
}

TEST(CliRobustness, RgbdViewsWhoseBlobsDisagreeWithTheirCountAreRefused) {
    auto dir = scratch("robust-rgbd");
    auto db = dir / "r.heftdb";
    ASSERT_EQ(runHeft({"rgbd-teach", "--db", db.string(), "--name", "thing", "--sim-object", "0", "--set",
                       "rgbd_sim.objects=2"}).exitCode, 0);
    sql(db, "PRAGMA ignore_check_constraints = ON; UPDATE rgbd_views SET keypoints = keypoints + 7;");
    auto r = runHeft({"db", "check", db.string()});
    EXPECT_NE(r.exitCode, 0);
    EXPECT_NE(r.err.find("keypoint count"), std::string::npos) << r.err;
    EXPECT_TRUE(refused(runHeft({"db", "export", db.string(), "--json", (dir / "x.json").string()}), "r.heftdb"));
    EXPECT_TRUE(refused(runHeft({"rgbd-recognize", "--db", db.string(), "--sim-scene", "0", "--set", "rgbd_sim.objects=2"}),
                        "r.heftdb"));
}

TEST(CliRobustness, CalibrationsThatCannotBeRightAreNotWritten) {
    auto data = shared("stereo/opencv-chessboard");
    if (!fs::exists(data / "left01.jpg")) GTEST_SKIP() << "../shared/data/stereo/opencv-chessboard is absent";
    auto dir = scratch("robust-calib");
    // The same pair four times.
    fs::create_directories(dir / "same");
    for (int k = 1; k <= 4; ++k) {
        fs::copy_file(data / "left01.jpg", dir / "same" / ("left0" + std::to_string(k) + ".jpg"));
        fs::copy_file(data / "right01.jpg", dir / "same" / ("right0" + std::to_string(k) + ".jpg"));
    }
    auto out = dir / "calib.yml";
    EXPECT_TRUE(refused(runHeft({"calibrate", "--images", (dir / "same").string(), "--out", out.string()}), "the same pair twice"));
    EXPECT_FALSE(fs::exists(out));
    // Left and right swapped.
    fs::create_directories(dir / "swapped");
    for (const char* n : {"01", "02", "03", "04", "05", "06"}) {
        fs::copy_file(data / ("left" + std::string(n) + ".jpg"), dir / "swapped" / ("right" + std::string(n) + ".jpg"));
        fs::copy_file(data / ("right" + std::string(n) + ".jpg"), dir / "swapped" / ("left" + std::string(n) + ".jpg"));
    }
    auto r = runHeft({"calibrate", "--images", (dir / "swapped").string(), "--out", out.string()});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_TRUE(r.err.find("swapped") != std::string::npos || r.err.find("reprojection error") != std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_TRUE(refused(runHeft({"calibrate", "--images", data.string(), "--square", "-1", "--out", out.string()}), "--square"));
}

TEST(CliRobustness, ConflictingFlagsAndOutOfRangeNumbersAreRefused) {
    HEFT_SKIP_WITHOUT("textures/board.jpg");
    auto dir = scratch("robust-flags");
    EXPECT_TRUE(refused(runHeft({"learn-image", "--db", (dir / "d.heftdb").string(), "--name", "x", "--image",
                                 shared("textures/board.jpg").string(), "--replace", "--add"}),
                        "cannot be given together"));
    EXPECT_FALSE(fs::exists(dir / "d.heftdb"));
    EXPECT_TRUE(refused(runHeft({"sim-record", "--fps", "1e9", "--frames", "1", "--out", (dir / "r").string()}), "--fps"));
    EXPECT_TRUE(refused(runHeft({"learn-image", "--db", "/no/such/folder/d.heftdb", "--name", "x", "--image",
                                 shared("textures/board.jpg").string()}),
                        "/no/such/folder/d.heftdb: cannot create the database"));
}

TEST(CliRobustness, PathsThatAreNotUtf8AreStoredAndExported) {
    HEFT_SKIP_WITHOUT("textures/board.jpg");
    auto dir = scratch("robust-utf8");
    auto odd = dir / std::string("caf\xe9");  // Latin-1, not UTF-8
    fs::create_directories(odd);
    fs::copy_file(shared("textures/board.jpg"), odd / "board.jpg");
    auto db = dir / "d.heftdb";
    ASSERT_EQ(runHeft({"learn-image", "--db", db.string(), "--name", "board", "--image", (odd / "board.jpg").string()}).exitCode, 0);
    auto r = runHeft({"db", "export", db.string(), "--json", (dir / "e.json").string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(dir / "e.json");
    EXPECT_NE(j["sessions"][0]["source"].get<std::string>().find("caf"), std::string::npos);
    EXPECT_EQ(runHeft({"db", "import", (dir / "copy.heftdb").string(), "--json", (dir / "e.json").string()}).exitCode, 0);
}

TEST(CliRobustness, ACalibrationOfAHugeImageIsRefusedBeforeAnyMapIsBuilt) {
    auto dir = scratch("robust-huge-calib");
    auto calib = dir / "huge.yml";
    std::ofstream(calib) << rawCalibration(20000, 20000, 9000, "1., 0., 0., 0., 1., 0., 0., 0., 1.");
    cv::Mat image(48, 64, CV_8UC3, cv::Scalar(80, 90, 100));
    cv::imwrite((dir / "l.png").string(), image);
    cv::imwrite((dir / "r.png").string(), image);
    auto r = runHeft({"stereo-match", "--calib", calib.string(), "--left", (dir / "l.png").string(), "--right",
                      (dir / "r.png").string(), "--json", (dir / "o.json").string()});
    EXPECT_TRUE(refused(r, "huge.yml")) << r.err;
    EXPECT_NE(r.err.find("20000x20000"), std::string::npos) << r.err;
}

TEST(CliRobustness, ToleranceAndRotationAreChecked) {
    auto dir = scratch("robust-values");
    auto rec = dir / "rec";
    ASSERT_EQ(runHeft({"sim-record", "--frames", "1", "--out", rec.string()}).exitCode, 0);
    for (const char* tol : {"-5", "nan", "2abc"})
        EXPECT_TRUE(refused(runHeft({"stereo-eval", "--recording", rec.string(), "--tolerance", tol, "--json",
                                     (dir / "e.json").string()}),
                            "--tolerance"))
            << tol;
    // A calibration whose R is not a rotation (scaled by 2).
    auto calib = dir / "scaled.yml";
    std::ofstream(calib) << rawCalibration(64, 48, 60, "2., 0., 0., 0., 2., 0., 0., 0., 0.25");
    cv::Mat image(48, 64, CV_8UC3, cv::Scalar(80, 90, 100));
    cv::imwrite((dir / "l.png").string(), image);
    auto r = runHeft({"stereo-match", "--calib", calib.string(), "--left", (dir / "l.png").string(), "--right",
                      (dir / "l.png").string(), "--json", (dir / "o.json").string()});
    EXPECT_TRUE(refused(r, "R is not a rotation")) << r.err;
}
