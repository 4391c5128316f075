// Hostile input, third round (issue 41): what the earlier rounds let through, each case refused
// with a message naming the file or value, nothing else changed.
#include "core/error.h"
#include "core/eval/image_recognition_eval.h"
#include "core/io/image_file.h"
#include "core/io/jpeg_check.h"
#include "core/io/json_strict.h"
#include "hw/settings.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <functional>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using heft::Error;
namespace fs = std::filesystem;

namespace {

::testing::AssertionResult refusedNaming(const std::function<void()>& f, const std::string& fragment) {
    try {
        f();
    } catch (const Error& e) {
        if (std::string(e.what()).find(fragment) != std::string::npos) return ::testing::AssertionSuccess();
        return ::testing::AssertionFailure() << "the message does not name '" << fragment << "': " << e.what();
    }
    return ::testing::AssertionFailure() << "accepted";
}

struct Folder {
    fs::path dir = fs::temp_directory_path() / ("heft_hostile_" + std::to_string(::getpid()) + "_" +
                                                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    Folder() { fs::create_directories(dir); }
    ~Folder() { fs::remove_all(dir); }
};

std::vector<unsigned char> photoJpeg() {
    cv::Mat image(240, 320, CV_8UC3);
    cv::randu(image, 0, 255);
    std::vector<unsigned char> jpeg;
    cv::imencode(".jpg", image, jpeg);
    return jpeg;
}

void write(const fs::path& p, const std::vector<unsigned char>& bytes) {
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

}  // namespace

// `0x10` was read as 16, and 1e308 for sift.sigma passed validation to end in OpenCV's assertion.
TEST(HostileParameters, OnlyDecimalNumbersInARunnableRangeAreAccepted) {
    heft::hw::Settings s;
    EXPECT_TRUE(refusedNaming([&] { s.registry().set("sift.sigma", "0x10"); }, "sift.sigma"));
    EXPECT_TRUE(refusedNaming([&] { s.registry().set("sift.sigma", "inf"); }, "not a finite decimal number"));
    EXPECT_TRUE(refusedNaming([&] { s.registry().set("sift.sigma", "nan"); }, "sift.sigma"));
    EXPECT_TRUE(refusedNaming([&] { s.registry().set("sift.sigma", "1e308"); }, "sift.sigma must be in"));
    EXPECT_TRUE(refusedNaming([&] { s.registry().set("sift.sigma", "1e-300"); }, "sift.sigma must be in"));
    EXPECT_TRUE(refusedNaming([&] { s.registry().set("sift.octave_layers", "1000000"); }, "sift.octave_layers must be in"));
    EXPECT_TRUE(refusedNaming([&] { s.registry().set("motion.kinematics_lag_step_s", "1e-300"); }, "kinematics_lag_step_s"));
    EXPECT_DOUBLE_EQ(s.sift.sigma, 1.6) << "nothing changed";
    EXPECT_EQ(s.sift.octave_layers, 3);
    s.registry().set("sift.sigma", "+2.5");
    EXPECT_DOUBLE_EQ(s.sift.sigma, 2.5);
    s.registry().set("sift.sigma", "16e-1");
    EXPECT_DOUBLE_EQ(s.sift.sigma, 1.6);
}

// Every number a user can set has a finite range (the reason in its description), so no value a
// run accepts can exhaust the machine. Seeds are any integer: they only pick random sequences.
TEST(HostileParameters, EveryNumberHasBoundsAndTheirReason) {
    heft::hw::Settings s;
    for (const auto& p : s.registry().list()) {
        if (p.type != "real" && p.type != "integer") continue;
        if (p.name.size() >= 4 && p.name.compare(p.name.size() - 4, 4, "seed") == 0) continue;
        EXPECT_TRUE(std::isfinite(p.limits.min) && std::isfinite(p.limits.max)) << p.name << ": " << p.limits.describe();
    }
}

// A --params file holding an old name and its new one: the old one silently won.
TEST(HostileParameters, AnOldNameBesideItsNewOneIsRefused) {
    heft::hw::Settings s;
    EXPECT_TRUE(refusedNaming([&] { s.registry().setFromJson(R"({"recog.refine_px": "2", "recog.model_px": "1.5"})", "p.json"); },
                              "recog.model_px"));
    EXPECT_TRUE(refusedNaming([&] { s.registry().setAssignments({"recog.model_px=1.5", "recog.refine_px=2"}); }, "recog.refine_px"));
    EXPECT_DOUBLE_EQ(s.recog.model_px, 1.0) << "nothing changed";
    s.registry().setAssignments({"recog.model_px=1.5", "recog.model_px=2"});  // one name twice: the last, as before
    EXPECT_DOUBLE_EQ(s.recog.model_px, 2.0);
}

TEST(HostileJson, AKeyGivenTwiceInOneObjectIsRefusedByName) {
    EXPECT_TRUE(refusedNaming([] { heft::parseJsonStrict(R"({"a": 1, "b": {"c": 1, "c": 2}})", "t.json"); }, "'c'"));
    EXPECT_TRUE(refusedNaming([] { heft::parseJsonStrict(R"({"a": 1, "a": 1})", "t.json"); }, "t.json"));
    auto same = heft::parseJsonStrict(R"({"a": {"x": 1}, "b": {"x": 2}, "l": [{"x": 1}, {"x": 2}]})", "t.json");
    ASSERT_TRUE(same);
    EXPECT_EQ((*same)["b"]["x"], 2);
    EXPECT_FALSE(heft::parseJsonStrict("{not json", "t.json"));
    heft::hw::Settings s;
    EXPECT_TRUE(refusedNaming([&] { s.registry().setFromJson(R"({"sift.sigma": "1.2", "sift.sigma": "2"})", "p.json"); },
                              "'sift.sigma' is given twice"));
}

// A JPEG cut short or with garbage in its scan decoded to a grey-filled image with exit 0.
TEST(HostileImages, ADamagedJpegIsRefusedAWholeOneRead) {
    Folder f;
    const auto whole = photoJpeg();
    EXPECT_EQ(heft::jpegDamage(whole.data(), whole.size()), "");
    auto cut = whole;
    cut.resize(cut.size() / 2);
    EXPECT_NE(heft::jpegDamage(cut.data(), cut.size()), "");
    auto noEnd = whole;
    noEnd.resize(noEnd.size() - 2);  // the end marker alone missing
    EXPECT_NE(heft::jpegDamage(noEnd.data(), noEnd.size()), "");
    auto garbage = whole;
    for (size_t i = garbage.size() / 2; i < garbage.size() / 2 + 300; ++i) garbage[i] = (unsigned char)(i * 7919);
    EXPECT_NE(heft::jpegDamage(garbage.data(), garbage.size()), "");

    write(f.dir / "whole.jpg", whole);
    write(f.dir / "cut.jpg", cut);
    write(f.dir / "garbage.jpg", garbage);
    EXPECT_EQ(heft::readImageFile((f.dir / "whole.jpg").string(), cv::IMREAD_COLOR).size(), cv::Size(320, 240));
    for (const char* name : {"cut.jpg", "garbage.jpg"}) {
        const std::string path = (f.dir / name).string();
        EXPECT_TRUE(refusedNaming([&] { heft::readImageFile(path, cv::IMREAD_COLOR); }, path));
        EXPECT_TRUE(refusedNaming([&] { heft::readImageFile(path, cv::IMREAD_COLOR); }, "damaged"));
    }
}

// Duplicate keys (the last silently won) and an outline that crosses itself were accepted.
TEST(HostileTruth, RepeatedKeysAndCrossingOutlinesAreRefused) {
    Folder f;
    cv::imwrite((f.dir / "00001.jpg").string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3)));
    auto truthWith = [&](const std::string& text) {
        const auto p = f.dir / "truth.json";
        std::ofstream(p) << text;
        return p.string();
    };
    const std::string square = R"([[0, 0], [10, 0], [10, 10], [0, 10]])", bowTie = R"([[0, 0], [10, 10], [10, 0], [0, 10]])";
    const std::string good = truthWith(R"({"queries": {"00001": [{"model": "a", "corners": )" + square + "}]}}");
    EXPECT_EQ(heft::loadImageTruth(good, f.dir.string(), {"a"}).size(), 1u);
    const std::string twice =
        truthWith(R"({"queries": {"00001": [{"model": "a", "corners": )" + square + "}], \"00001\": []}}");
    EXPECT_TRUE(refusedNaming([&] { heft::loadImageTruth(twice, f.dir.string(), {"a"}); }, "'00001' is given twice"));
    const std::string crossing = truthWith(R"({"queries": {"00001": [{"model": "a", "corners": )" + bowTie + "}]}}");
    EXPECT_TRUE(refusedNaming([&] { heft::loadImageTruth(crossing, f.dir.string(), {"a"}); }, "crosses itself"));
}
