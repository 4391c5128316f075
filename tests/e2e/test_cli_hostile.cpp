// Hostile input, third round (issue 41), as a user's command line meets it: each case exit 2 with
// a message naming the file or value (or the right answer), and nothing stored changed.
#include "cli_expect.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sys/resource.h>

#include <fstream>

using namespace heft::test;
namespace fs = std::filesystem;

namespace {



// A textured photo, as a JPEG; `keep` of its bytes only (0: all).
fs::path photo(const fs::path& dir, const std::string& name, size_t keep = 0) {
    cv::Mat image(240, 320, CV_8UC3);
    cv::randu(image, 0, 255);
    std::vector<unsigned char> jpeg;
    cv::imencode(".jpg", image, jpeg);
    if (keep) jpeg.resize(keep);
    auto p = dir / name;
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(jpeg.data()), std::streamsize(jpeg.size()));
    return p;
}

fs::path learnedDatabase(const fs::path& dir) {
    auto db = dir / "objects.heftdb";
    auto r = runHeft({"learn-image", "--db", db.string(), "--name", "noise", "--image", photo(dir, "model.jpg").string()});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return db;
}

}  // namespace

// A truncated JPEG was learned (and recognised) from a grey-filled image with exit 0.
TEST(CliHostile, ADamagedJpegIsNeitherLearnedNorRecognisedAndAFolderSaysWhatItSkipped) {
    auto dir = scratch("hostile-jpeg");
    auto db = learnedDatabase(dir);
    const std::string before = bytesOf(db);
    auto cut = photo(dir, "cut.jpg", 5000);
    EXPECT_TRUE(refused(runHeft({"learn-image", "--db", db.string(), "--name", "cut", "--image", cut.string()}), "damaged"));
    EXPECT_EQ(bytesOf(db), before) << "nothing stored";
    EXPECT_TRUE(refused(runHeft({"recognize", "--db", db.string(), "--image", cut.string(), "--json", (dir / "r.json").string()}),
                        cut.string()));

    // A folder: the damaged photo and a stray text file named on stderr and in the JSON, the rest recognised.
    fs::create_directories(dir / "photos");
    fs::copy_file(dir / "model.jpg", dir / "photos" / "a.jpg");
    fs::copy_file(cut, dir / "photos" / "b.jpg");
    std::ofstream(dir / "photos" / "notes.txt") << "not a photo";
    auto json = dir / "folder.json";
    auto r = runHeft({"recognize", "--db", db.string(), "--images", (dir / "photos").string(), "--json", json.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(json);
    EXPECT_EQ(j["images"].size(), 1u);
    ASSERT_EQ(j["skipped"].size(), 2u) << j.dump(1);
    EXPECT_NE(j["skipped"][0]["file"].get<std::string>().find("b.jpg"), std::string::npos);
    EXPECT_NE(j["skipped"][0]["reason"].get<std::string>().find("damaged"), std::string::npos);
    EXPECT_NE(j["skipped"][1]["file"].get<std::string>().find("notes.txt"), std::string::npos);
    EXPECT_NE(r.err.find("skipped"), std::string::npos);
    EXPECT_NE(r.err.find("notes.txt"), std::string::npos);
}

// A 30000 x 10 strip ended in OpenCV's resize assertion.
TEST(CliHostile, AStripTooThinToRecogniseIsRefusedByItsSize) {
    auto dir = scratch("hostile-strip");
    auto db = learnedDatabase(dir);
    auto strip = dir / "strip.png";
    cv::imwrite(strip.string(), cv::Mat(10, 30000, CV_8UC3, cv::Scalar(10, 200, 30)));
    EXPECT_TRUE(refused(runHeft({"recognize", "--db", db.string(), "--image", strip.string(), "--json", (dir / "r.json").string()}),
                        "30000x10"));
    EXPECT_TRUE(refused(runHeft({"learn-image", "--db", db.string(), "--name", "strip", "--image", strip.string()}), "strip.png"));
}

// sift.octave_layers=1000000 grew to 6.7 GB; sift.sigma=1e308 ended in an OpenCV assertion; an old
// name beside its new one in --params: the old silently won.
TEST(CliHostile, ParametersARunCannotSurviveAreRefusedBeforeAnyWork) {
    auto dir = scratch("hostile-params");
    auto model = photo(dir, "model.jpg");
    auto db = dir / "objects.heftdb";
    for (const char* set : {"sift.octave_layers=1000000", "sift.sigma=1e308", "sift.sigma=1e-300", "sift.sigma=0x10"}) {
        SCOPED_TRACE(set);
        EXPECT_TRUE(refused(runHeft({"learn-image", "--db", db.string(), "--name", "m", "--image", model.string(), "--set", set}),
                            std::string(set).substr(0, std::string(set).find('='))));
    }
    EXPECT_FALSE(fs::exists(db)) << "refused before the database was opened";
    auto params = dir / "params.json";
    std::ofstream(params) << R"({"recog.refine_px": "2", "recog.model_px": "1.5"})";
    EXPECT_TRUE(refused(runHeft({"learn-image", "--db", db.string(), "--name", "m", "--image", model.string(), "--params",
                                 params.string()}), "recog.refine_px"));
    std::ofstream(params) << R"({"sift.sigma": "1.2", "sift.sigma": "2"})";
    EXPECT_TRUE(refused(runHeft({"learn-image", "--db", db.string(), "--name", "m", "--image", model.string(), "--params",
                                 params.string()}), "given twice"));
}

// ulimit -f: SIGXFSZ killed `db export` (exit 153, no message) and left .OUT.tmp-PID-N behind.
TEST(CliHostile, AFileSizeLimitIsAnErrorThatLeavesTheOldFileAndNoTemporary) {
    auto dir = scratch("hostile-fsize");
    auto db = learnedDatabase(dir);
    auto out = dir / "export" / "objects.json";
    fs::create_directories(out.parent_path());
    std::ofstream(out) << "the old export";
    rlimit old {};
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
    rlimit limited = old;
    limited.rlim_cur = 64 * 1024;  // the export of one learned photo is far larger
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limited), 0);
    auto r = runHeft({"db", "export", db.string(), "--json", out.string()});
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &old), 0);
    EXPECT_TRUE(refused(r, "File too large"));
    EXPECT_EQ(bytesOf(out), "the old export");
    size_t entries = 0;
    for (const auto& e : fs::directory_iterator(out.parent_path())) entries += e.path() != out;
    EXPECT_EQ(entries, 0u) << "no temporary left beside it";
}
