// The hnswlib graph the recognizer searches (issue 44): the neighbours it finds, the same graph
// from the same data, and a stored graph used only when it is the one asked for and whole.
#include "core/error.h"
#include "core/recog/hnsw_index.h"
#include "core/recog/recognizer.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

using namespace heft;
namespace fs = std::filesystem;

namespace {

// Rows of 128 bytes in clusters (as SIFT's are), and queries near some rows.
cv::Mat bytes(int rows, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> u(0, 255), cluster(0, 49);
    std::normal_distribution<float> spread(0, 12);
    cv::Mat centres(50, 128, CV_8U), data(rows, 128, CV_8U);
    for (int i = 0; i < centres.rows; ++i)
        for (int c = 0; c < 128; ++c) centres.at<uint8_t>(i, c) = uint8_t(u(rng));
    for (int i = 0; i < rows; ++i) {
        const int k = cluster(rng);
        for (int c = 0; c < 128; ++c) data.at<uint8_t>(i, c) = cv::saturate_cast<uint8_t>(centres.at<uint8_t>(k, c) + spread(rng));
    }
    return data;
}

cv::Mat queriesNear(const cv::Mat& data, int every) {
    std::mt19937 rng(3);
    std::normal_distribution<float> noise(0, 2);
    cv::Mat q(data.rows / every, 128, CV_32F);
    for (int i = 0; i < q.rows; ++i)
        for (int c = 0; c < 128; ++c) q.at<float>(i, c) = std::round(std::clamp(data.at<uint8_t>(i * every, c) + noise(rng), 0.f, 255.f));
    return q;
}

std::string bytesOf(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

struct HnswIndexTest : ::testing::Test {
    fs::path dir = fs::temp_directory_path() / ("heft_hnsw_" + std::to_string(::getpid()) + "_" +
                                                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::string path = (dir / "objects.heftdb.hnsw").string();
    void SetUp() override { fs::create_directories(dir); }
    void TearDown() override { fs::remove_all(dir); }
};

}  // namespace

TEST_F(HnswIndexTest, FindsTheNearestRowsAsAnExactSearchDoes) {
    const cv::Mat data = bytes(5000, 1), queries = queriesNear(data, 10);
    auto index = HnswIndex::build(data, {});
    cv::Mat idx, dist;
    index->knn(queries, 8, idx, dist);
    cv::Mat asFloat;
    data.convertTo(asFloat, CV_32F);
    int same = 0;
    for (int i = 0; i < queries.rows; ++i) {
        int best = -1;
        double bestD = INFINITY;
        for (int r = 0; r < asFloat.rows; ++r) {
            const double d = cv::norm(queries.row(i), asFloat.row(r), cv::NORM_L2SQR);
            if (d < bestD) bestD = d, best = r;
        }
        same += idx.at<int>(i, 0) == best;
        EXPECT_FLOAT_EQ(dist.at<float>(i, 0), float(cv::norm(queries.row(i), asFloat.row(idx.at<int>(i, 0)), cv::NORM_L2SQR)));
        for (int j = 1; j < 8; ++j) EXPECT_LE(dist.at<float>(i, j - 1), dist.at<float>(i, j)) << "nearest first";
    }
    EXPECT_GE(same, int(0.98 * queries.rows)) << same << " of " << queries.rows;
}

TEST_F(HnswIndexTest, TheSameDataGivesTheSameGraphAndAStoredOneTheSameNeighbours) {
    const cv::Mat data = bytes(4000, 2), queries = queriesNear(data, 20);
    auto a = HnswIndex::build(data, {}), b = HnswIndex::build(data, {});
    ASSERT_TRUE(a->save(path, "k"));
    const std::string first = bytesOf(path);
    ASSERT_TRUE(b->save(path, "k"));
    EXPECT_EQ(bytesOf(path), first) << "two builds of one database differ";
    auto loaded = HnswIndex::load(path, "k", data.rows, {});
    ASSERT_NE(loaded, nullptr);
    cv::Mat i1, d1, i2, d2;
    a->knn(queries, 32, i1, d1);
    loaded->knn(queries, 32, i2, d2);
    EXPECT_EQ(cv::countNonZero(i1 != i2), 0);
}

TEST_F(HnswIndexTest, AnotherKeyOtherRowsOrOtherParametersAreNotLoaded) {
    const cv::Mat data = bytes(4000, 3);
    ASSERT_TRUE(HnswIndex::build(data, {})->save(path, "k"));
    std::string why;
    EXPECT_EQ(HnswIndex::load(path, "other", data.rows, {}, &why), nullptr);
    EXPECT_EQ(why, "stale");
    EXPECT_EQ(HnswIndex::load(path, "k", data.rows + 1, {}, &why), nullptr);
    HnswParams other;
    other.m = 8;
    EXPECT_EQ(HnswIndex::load(path, "k", data.rows, other, &why), nullptr);
    EXPECT_EQ(why, "built with other parameters");
}

// A file replaced as Heft replaces one (a new file renamed into place): a graph mapped from the
// old one keeps reading the old, whole file.
static void replaceWith(const std::string& path, const std::string& bytes) {
    std::ofstream(path + ".new", std::ios::binary | std::ios::trunc) << bytes;
    fs::rename(path + ".new", path);
}

TEST_F(HnswIndexTest, ACutShortFileIsRefusedAndAForgedLinkNeverFollowed) {
    const cv::Mat data = bytes(4000, 4);
    ASSERT_TRUE(HnswIndex::build(data, {})->save(path, "k"));
    const std::string whole = bytesOf(path), key = bytesOf(path + ".json");
    std::string why;
    for (size_t keep : {size_t(10), size_t(96), whole.size() / 2, whole.size() - 1}) {
        std::ofstream(path, std::ios::binary | std::ios::trunc) << whole.substr(0, keep);
        EXPECT_EQ(HnswIndex::load(path, "k", data.rows, {}, &why), nullptr) << keep;
    }
    // The key rewritten to match a cut file: hnswlib's own reader would read past its end.
    std::string cut = whole.substr(0, whole.size() - 100);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << cut;
    std::string forgedKey = key;
    const auto at = forgedKey.find(std::to_string(whole.size()));
    ASSERT_NE(at, std::string::npos);
    forgedKey.replace(at, std::to_string(whole.size()).size(), std::to_string(cut.size()));
    std::ofstream(path + ".json", std::ios::binary | std::ios::trunc) << forgedKey;
    EXPECT_EQ(HnswIndex::load(path, "k", data.rows, {}, &why), nullptr);
    // A bottom-layer link of the first node pointed outside the graph, the size and key as
    // written: the bulk is not read on open, so it opens, and the search that follows the link
    // stops with an Error naming the file (never reading outside); db check's full check finds it.
    std::string forged = whole;
    const uint32_t outside = 1000000;
    std::memcpy(forged.data() + 96 + 4, &outside, 4);
    replaceWith(path, forged);
    std::ofstream(path + ".json", std::ios::binary | std::ios::trunc) << key;
    auto opened = HnswIndex::load(path, "k", data.rows, {}, &why);
    ASSERT_NE(opened, nullptr) << why;
    cv::Mat query, indices, distances;
    data.row(0).convertTo(query, CV_32F);
    try {
        opened->knn(query, 8, indices, distances);
        ADD_FAILURE() << "a search through the forged link";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(path + ": a link leads outside the graph"), std::string::npos) << e.what();
    }
    EXPECT_EQ(HnswIndex::fileProblem(path), "a link leads outside the graph");
    // Its link count beyond the layer's: the same.
    forged = whole;
    const uint32_t count = 0xffff;
    std::memcpy(forged.data() + 96, &count, 4);
    replaceWith(path, forged);
    opened = HnswIndex::load(path, "k", data.rows, {}, &why);
    ASSERT_NE(opened, nullptr) << why;
    EXPECT_THROW(opened->knn(query, 8, indices, distances), Error);
    EXPECT_EQ(HnswIndex::fileProblem(path), "a node has more links than allowed");
    opened.reset();
    replaceWith(path, whole);
    EXPECT_EQ(HnswIndex::fileProblem(path), "") << "the graph as written is whole";
    // A row count in the header that is not the data's.
    forged = whole;
    const size_t rows = 5000000;
    std::memcpy(forged.data() + 16, &rows, sizeof rows);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << forged;
    EXPECT_EQ(HnswIndex::load(path, "k", data.rows, {}, &why), nullptr);
    EXPECT_EQ(why, "built over another number of rows");
}

TEST_F(HnswIndexTest, AFifoInPlaceOfTheGraphIsNeverRead) {
    const cv::Mat data = bytes(4000, 5);
    ASSERT_TRUE(HnswIndex::build(data, {})->save(path, "k"));
    fs::remove(path);
    ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
    std::string why;
    EXPECT_EQ(HnswIndex::load(path, "k", data.rows, {}, &why), nullptr);
    EXPECT_EQ(why, "absent");
}

namespace {

// Two objects over 6,000 rows of bytes(6000, seed), alternating; image-learned (no positions).
db::ObjectFeatureSet twoObjects(unsigned seed) {
    db::ObjectFeatureSet set;
    set.objectNames = {"a", "b"};
    bytes(6000, seed).convertTo(set.descriptors, CV_32F);
    for (int i = 0; i < set.descriptors.rows; ++i) {
        set.objectOf.push_back(i % 2), set.snapshotOf.push_back(i % 2), set.pointOf.push_back(i);
        set.keypoints.emplace_back(float(i % 640), float(i % 480));
        set.sizes_px.push_back(4);
        set.positions_m.push_back(Eigen::Vector3f::Constant(NAN));
        set.imageSizeOf.emplace_back(640, 480);
    }
    return set;
}

// A photo whose features are near every 60th of those rows.
SceneFeatures photoNear(unsigned seed) {
    SceneFeatures scene;
    scene.descriptors = queriesNear(bytes(6000, seed), 60);
    for (int i = 0; i < scene.descriptors.rows; ++i) scene.points.emplace_back(float(i), float(i));
    scene.imageSize = {640, 480};
    return scene;
}

}  // namespace

// The recognizer over SIFT's bytes: hnswlib searches them, and its graph is kept and reused.
TEST_F(HnswIndexTest, TheRecognizerKeepsItsGraphBesideTheDatabase) {
    const db::ObjectFeatureSet set = twoObjects(6);
    const IndexFile file = indexFileBeside((dir / "objects.heftdb").string(), 3);
    Recognizer first(set, RecognitionParams{}, &file);
    EXPECT_EQ(first.indexLibrary(), "hnswlib");
    EXPECT_EQ(first.indexSource(), "built");
    EXPECT_TRUE(fs::exists(dir / "objects.heftdb.hnsw"));
    Recognizer second(set, RecognitionParams{}, &file);
    EXPECT_EQ(second.indexSource(), "loaded");
    RecognitionParams flann;
    flann.index = "flann";
    EXPECT_EQ(Recognizer(set, flann, &file).indexLibrary(), "flann");
    const SceneFeatures scene = photoNear(6);
    const Recognition a = first.recognize(scene), b = second.recognize(scene);
    EXPECT_EQ(a.nearestRow, b.nearestRow);
    int itself = 0;
    for (size_t i = 0; i < a.nearestRow.size(); ++i) itself += a.nearestRow[i] == int(i * 60);
    EXPECT_GE(itself, int(0.95 * a.nearestRow.size()));
}

// A graph file whose bottom layer was damaged after it was written opens (that layer is not read
// on open); the first search to meet the damage builds the graph anew, keeps it in place of the
// file, and gives the neighbours an intact graph gives.
TEST_F(HnswIndexTest, ARecognizerWhoseGraphFileIsDamagedBuildsItAnewAndRecognises) {
    const db::ObjectFeatureSet set = twoObjects(8);
    const IndexFile file = indexFileBeside((dir / "objects.heftdb").string(), 3);
    const SceneFeatures scene = photoNear(8);
    const Recognition intact = Recognizer(set, RecognitionParams{}, &file).recognize(scene);
    // Every bottom-layer node's first link pointed outside, written as a new file renamed into
    // place (as Heft writes), so that no mapping of the old one is cut short.
    const std::string graph = (dir / "objects.heftdb.hnsw").string(), whole = bytesOf(graph);
    std::string forged = whole;
    const size_t node = 4 + 32 * 4 + 128 + 8;  // links (count, 2M ids), the descriptor, the label (size_t)
    const uint32_t outside = 1000000;
    for (size_t at = 96; at + node <= 96 + 6000 * node; at += node) std::memcpy(forged.data() + at + 4, &outside, 4);
    std::ofstream(graph + ".forged", std::ios::binary | std::ios::trunc) << forged;
    fs::rename(graph + ".forged", graph);
    Recognizer damaged(set, RecognitionParams{}, &file);
    EXPECT_EQ(damaged.indexSource(), "loaded") << "the bottom layer is not read on open";
    const Recognition rebuilt = damaged.recognize(scene);
    EXPECT_EQ(rebuilt.nearestRow, intact.nearestRow);
    EXPECT_EQ(bytesOf(graph), whole) << "the rebuilt graph (one thread: the same graph) replaced the file";
    EXPECT_EQ(HnswIndex::fileProblem(graph), "");
}
