// The recognizer's index kept beside the database (issue 17): built once, loaded while the
// database and the parameters are the same, rebuilt (never trusted) when anything differs.
#include "core/recog/index_file.h"
#include "core/recog/kdtree_file.h"
#include "core/recog/recognizer.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <random>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <iterator>

using namespace heft;
namespace fs = std::filesystem;

namespace {

// 6000 image-learned features of 3 objects (above the exact-search size, so KD-trees are built).
db::ObjectFeatureSet features(unsigned seed = 1) {
    db::ObjectFeatureSet set;
    set.objectNames = {"a", "b", "c"};
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0, 1);
    const int n = 6000;
    set.descriptors.create(n, 128, CV_32F);
    for (int i = 0; i < n; ++i) {
        float* d = set.descriptors.ptr<float>(i);
        float norm = 0;
        for (int k = 0; k < 128; ++k) {
            d[k] = u(rng);
            norm += d[k] * d[k];
        }
        for (int k = 0; k < 128; ++k) d[k] *= 512 / std::sqrt(norm);
        set.objectOf.push_back(i % 3), set.snapshotOf.push_back(i % 3), set.pointOf.push_back(i);
        set.keypoints.emplace_back(u(rng) * 640, u(rng) * 480);
        set.sizes_px.push_back(4);
        set.positions_m.push_back(Eigen::Vector3f::Constant(NAN));
        set.imageSizeOf.emplace_back(640, 480);
    }
    return set;
}

// Some database rows, slightly changed, as a scene: the neighbours say whether two indexes agree.
SceneFeatures sceneFrom(const db::ObjectFeatureSet& set) {
    SceneFeatures scene;
    scene.descriptors.create(300, 128, CV_32F);
    std::mt19937 rng(9);
    std::normal_distribution<float> noise(0, 3);
    for (int i = 0; i < 300; ++i) {
        set.descriptors.row(i * 17).copyTo(scene.descriptors.row(i));
        for (int k = 0; k < 128; ++k) scene.descriptors.at<float>(i, k) += noise(rng);
        scene.points.push_back(set.keypoints[size_t(i * 17)]);
    }
    scene.imageSize = {640, 480};
    return scene;
}

struct IndexFileTest : ::testing::Test {
    fs::path dir = fs::temp_directory_path() / ("heft_index_" + std::to_string(::getpid()) + "_" +
                                                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    void SetUp() override { fs::create_directories(dir); }
    void TearDown() override { fs::remove_all(dir); }
    IndexFile file(int64_t revision = 7) const { return indexFileBeside((dir / "objects.heftdb").string(), revision); }
};

}  // namespace

TEST_F(IndexFileTest, BuiltOnceThenLoadedWithTheSameNeighbours) {
    const IndexFile f = file();
    Recognizer first(features(), RecognitionParams{}, &f);
    EXPECT_EQ(first.indexSource(), "built");
    EXPECT_TRUE(fs::exists(f.path));
    EXPECT_TRUE(fs::exists(f.path + ".json"));
    Recognizer second(features(), RecognitionParams{}, &f);
    EXPECT_EQ(second.indexSource(), "loaded");
    const SceneFeatures scene = sceneFrom(features());
    Recognition a = first.recognize(scene), b = second.recognize(scene);
    EXPECT_EQ(a.nearestRow, b.nearestRow);
    EXPECT_EQ(a.matchedObject, b.matchedObject);
    for (size_t i = 0; i < a.nearestRow.size(); ++i) EXPECT_EQ(a.nearestRow[i], int(i * 17)) << i;
}

TEST_F(IndexFileTest, AnotherRevisionOrOtherFeaturesOrOtherTreesAreRebuilt) {
    EXPECT_EQ(Recognizer(features(), RecognitionParams{}, nullptr).indexSource(), "built");  // no file: nothing kept
    EXPECT_FALSE(fs::exists(file().path));
    const IndexFile at7 = file(7), at8 = file(8);
    EXPECT_EQ(Recognizer(features(), RecognitionParams{}, &at7).indexSource(), "built");
    EXPECT_EQ(Recognizer(features(), RecognitionParams{}, &at8).indexSource(), "built") << "the database changed";
    EXPECT_EQ(Recognizer(features(2), RecognitionParams{}, &at8).indexSource(), "built") << "other rows, same revision";
    RecognitionParams trees;
    trees.kd_trees = 2;
    EXPECT_EQ(Recognizer(features(2), trees, &at8).indexSource(), "built") << "other index parameters";
    EXPECT_EQ(Recognizer(features(2), trees, &at8).indexSource(), "loaded");
}

TEST_F(IndexFileTest, AnAlteredOrTruncatedIndexIsRebuiltNotTrusted) {
    const IndexFile f = file();
    Recognizer(features(), RecognitionParams{}, &f);
    {
        std::fstream io(f.path, std::ios::in | std::ios::out | std::ios::binary);
        io.seekp(std::streamoff(fs::file_size(f.path) / 2));
        io.put('\x5a');
    }
    EXPECT_EQ(Recognizer(features(), RecognitionParams{}, &f).indexSource(), "built");
    fs::resize_file(f.path, fs::file_size(f.path) / 3);
    EXPECT_EQ(Recognizer(features(), RecognitionParams{}, &f).indexSource(), "built");
    std::ofstream(f.path + ".json") << "{ not json";
    EXPECT_EQ(Recognizer(features(), RecognitionParams{}, &f).indexSource(), "built");
    EXPECT_EQ(Recognizer(features(), RecognitionParams{}, &f).indexSource(), "loaded") << "the rebuilt one was stored";
}

TEST_F(IndexFileTest, KeepIndexOffOrAnUnwritableFolderStoresNothing) {
    RecognitionParams off;
    off.keep_index = false;
    const IndexFile f = file();
    EXPECT_EQ(Recognizer(features(), off, &f).indexSource(), "built");
    EXPECT_FALSE(fs::exists(f.path));
    const IndexFile nowhere = indexFileBeside((dir / "missing" / "objects.heftdb").string(), 1);
    EXPECT_EQ(Recognizer(features(), RecognitionParams{}, &nowhere).indexSource(), "built");
    EXPECT_FALSE(fs::exists(dir / "missing"));
}

TEST_F(IndexFileTest, ASmallDatabaseIsSearchedExactlyWithNothingToKeep) {
    db::ObjectFeatureSet small = features();
    small.descriptors = small.descriptors.rowRange(0, 100).clone();
    small.objectOf.resize(100), small.snapshotOf.resize(100), small.pointOf.resize(100), small.keypoints.resize(100), small.sizes_px.resize(100);
    small.positions_m.resize(100), small.imageSizeOf.resize(100);
    const IndexFile f = file();
    EXPECT_EQ(Recognizer(std::move(small), RecognitionParams{}, &f).indexSource(), "linear");
    EXPECT_FALSE(fs::exists(f.path));
}

// Issue 41: a FIFO or a device in the index's place is never read (a FIFO blocked the open
// forever, /dev/zero was read without end); the index is built and put in its place instead.
TEST_F(IndexFileTest, AFifoOrADeviceInPlaceOfTheIndexIsRebuiltNeverRead) {
    const IndexFile f = file();
    { Recognizer first(features(), RecognitionParams{}, &f); }
    for (const char* what : {"fifo index", "fifo key", "zero index", "zero key"}) {
        SCOPED_TRACE(what);
        const std::string target = std::string(what).find("key") != std::string::npos ? f.path + ".json" : f.path;
        fs::remove(target);
        if (std::string(what).find("fifo") != std::string::npos) ASSERT_EQ(::mkfifo(target.c_str(), 0600), 0);
        else fs::create_symlink("/dev/zero", target);
        const auto t0 = std::chrono::steady_clock::now();
        Recognizer again(features(), RecognitionParams{}, &f);
        EXPECT_EQ(again.indexSource(), "built");
        EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30);
        EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(target))) << "the rebuilt index replaces what was there";
        Recognizer loaded(features(), RecognitionParams{}, &f);
        EXPECT_EQ(loaded.indexSource(), "loaded");
    }
}

// Issue 41: kill -9 while the index was written left DB.flann.tmp-PID (megabytes) for ever.
TEST_F(IndexFileTest, ATemporaryOfAProcessThatIsGoneIsRemovedALiveOneKept) {
    const IndexFile f = file();
    pid_t gone = ::fork();
    if (gone == 0) ::_exit(0);
    ASSERT_GT(gone, 0);
    ::waitpid(gone, nullptr, 0);
    const std::string stale = f.path + ".tmp-" + std::to_string(gone), live = f.path + ".tmp-" + std::to_string(::getppid());
    std::ofstream(stale) << "half an index";
    std::ofstream(live) << "being written";
    Recognizer r(features(), RecognitionParams{}, &f);
    EXPECT_FALSE(fs::exists(stale));
    EXPECT_TRUE(fs::exists(live)) << "its writer (this test's parent) is alive";
    EXPECT_TRUE(fs::exists(f.path));
}

// Issue 41: FLANN's reader trusts the file's counts and pointers. Behind a key forged to match
// (the checksum of the altered file written into DB.flann.json), a tree count of 2^30 allocated
// 8 GB, and a tree cut short loaded and asserted in the first search; both are rebuilt now.
TEST_F(IndexFileTest, AFileForgedToMatchItsKeyIsCheckedBeforeFlannReadsIt) {
    const IndexFile f = file();
    { Recognizer first(features(), RecognitionParams{}, &f); }
    std::string original;
    {
        std::ifstream in(f.path, std::ios::binary);
        original.assign(std::istreambuf_iterator<char>(in), {});
    }
    const auto data = features().descriptors;
    EXPECT_EQ(kdTreeFileProblem(f.path, data.rows, data.cols, RecognitionParams{}.kd_trees), "");
    auto forge = [&](std::string bytes) {
        std::ofstream(f.path, std::ios::binary | std::ios::trunc) << bytes;
        nlohmann::json key = nlohmann::json::parse(std::ifstream(f.path + ".json"));
        key["file_checksum"] = std::to_string(checksumOf(cv::Mat(1, int(bytes.size()), CV_8U, bytes.data())));
        std::ofstream(f.path + ".json", std::ios::trunc) << key.dump(1);
    };
    std::string manyTrees = original;
    const int32_t huge = 1 << 30;
    std::memcpy(manyTrees.data() + 60, &huge, 4);  // after the 56-byte header and the distance
    forge(manyTrees);
    EXPECT_NE(kdTreeFileProblem(f.path, data.rows, data.cols, 4), "");
    EXPECT_EQ(Recognizer(features(), RecognitionParams{}, &f).indexSource(), "built");
    forge(original.substr(0, original.size() / 3));
    EXPECT_NE(kdTreeFileProblem(f.path, data.rows, data.cols, 4).find("cut short"), std::string::npos);
    EXPECT_EQ(Recognizer(features(), RecognitionParams{}, &f).indexSource(), "built");
    std::string garbage = original;
    for (size_t i = 64; i < garbage.size(); ++i) garbage[i] = char(0x5a);  // every child "present"
    forge(garbage);
    EXPECT_NE(kdTreeFileProblem(f.path, data.rows, data.cols, 4), "");
    EXPECT_EQ(Recognizer(features(), RecognitionParams{}, &f).indexSource(), "built");
    EXPECT_EQ(Recognizer(features(), RecognitionParams{}, &f).indexSource(), "loaded") << "the rebuilt one is whole";
}
