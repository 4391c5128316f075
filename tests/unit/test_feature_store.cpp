// The recognizer's feature store (issue 44): what is written is what is mapped back, under its
// key only; a stale, cut short, altered or forged file is refused, never used.
#include "core/io/mapped_file.h"
#include "core/recog/feature_store.h"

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

// A prepared set of `n` features of two objects, descriptors whole numbers (SIFT's) or not.
PreparedFeatures prepared(int n, bool wholeNumbers) {
    PreparedFeatures p;
    db::ObjectFeatureSet& s = p.set;
    s.objectNames = {"cup", "tin"};
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> u(0, 255);
    s.descriptors.create(n, 128, CV_32F);
    for (int i = 0; i < n; ++i) {
        for (int k = 0; k < 128; ++k) s.descriptors.at<float>(i, k) = wholeNumbers ? std::floor(u(rng)) : u(rng);
        s.objectOf.push_back(i % 2), s.snapshotOf.push_back(10 + i % 2), s.pointOf.push_back(int64_t(i) << 32 | 7);
        s.keypoints.emplace_back(u(rng), u(rng));
        s.sizes_px.push_back(float(i % 9));
        s.positions_m.emplace_back(i % 3 ? Eigen::Vector3f(0.1f, 0.2f, float(i)) : Eigen::Vector3f::Constant(NAN));
        s.imageSizeOf.emplace_back(640 + i % 2, 480);
        p.sizes_m.push_back(0.01f * float(i % 5));
    }
    s.negatives = s.descriptors.rowRange(0, std::min(n, 5)).clone();
    if (wholeNumbers) {  // as the recognizer keeps SIFT's descriptors: bytes
        s.descriptors.convertTo(s.descriptors, CV_8U);
        s.negatives.convertTo(s.negatives, CV_8U);
    }
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(0.1, -0.2, 0.7);
    pose.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
    s.cameraFromGripperOf.emplace(10, pose);
    p.layouts.layouts = cv::Mat(2, kLayoutSide * kLayoutSide, CV_32F, cv::Scalar(0.5f));
    p.layouts.object = {0, 1}, p.layouts.view = {10, 11}, p.layouts.aspect = {1.5, 0.75};
    p.layouts.unrelatedDistances = {0.8f, 0.9f, 1.1f};
    return p;
}

bool write(const std::string& path, const std::string& key, const PreparedFeatures& p) {
    return writeFeatureStore(path, key, p.set, p.sizes_m, p.layouts);
}

std::string bytesOf(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

void overwrite(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

struct FeatureStoreTest : ::testing::Test {
    fs::path dir = fs::temp_directory_path() / ("heft_store_" + std::to_string(::getpid()) + "_" +
                                                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::string path = (dir / "objects.heftdb.features").string();
    void SetUp() override { fs::create_directories(dir); }
    void TearDown() override { fs::remove_all(dir); }

    std::string refusal(const std::string& key = "k") const {
        PreparedFeatures out;
        std::string problem;
        EXPECT_FALSE(openFeatureStore(path, key, out, &problem));
        return problem;
    }
};

}  // namespace

TEST_F(FeatureStoreTest, WhatIsWrittenIsMappedBackWithItsBytes) {
    const PreparedFeatures p = prepared(300, true);
    ASSERT_TRUE(write(path, "k", p));
    PreparedFeatures back;
    ASSERT_TRUE(openFeatureStore(path, "k", back));
    const auto& mapping = back.mapping;
    EXPECT_EQ(back.set.objectNames, p.set.objectNames);
    ASSERT_EQ(back.set.descriptors.type(), CV_8U);
    EXPECT_EQ(cv::norm(back.set.descriptors, p.set.descriptors, cv::NORM_INF), 0);
    // The descriptors are the file's own bytes, not a copy.
    EXPECT_GE(back.set.descriptors.data, mapping->data());
    EXPECT_LT(back.set.descriptors.data, mapping->data() + mapping->size());
    // So are the per-row columns (core/io/column.h): viewed in place, not copied.
    for (bool viewed : {back.set.objectOf.viewed(), back.set.snapshotOf.viewed(), back.set.pointOf.viewed(),
                        back.set.keypoints.viewed(), back.set.sizes_px.viewed(), back.set.positions_m.viewed(),
                        back.set.imageSizeOf.viewed(), back.sizes_m.viewed()})
        EXPECT_TRUE(viewed);
    EXPECT_EQ(back.set.negatives.rows, 5);
    EXPECT_EQ(back.set.objectOf, p.set.objectOf);
    EXPECT_EQ(back.set.snapshotOf, p.set.snapshotOf);
    EXPECT_EQ(back.set.pointOf, p.set.pointOf);
    EXPECT_EQ(back.set.keypoints, p.set.keypoints);
    EXPECT_EQ(back.set.sizes_px, p.set.sizes_px);
    EXPECT_EQ(back.set.imageSizeOf, p.set.imageSizeOf);
    EXPECT_EQ(back.sizes_m, p.sizes_m);
    ASSERT_EQ(back.set.positions_m.size(), p.set.positions_m.size());
    for (size_t i = 0; i < p.set.positions_m.size(); ++i)
        EXPECT_TRUE(back.set.positions_m[i] == p.set.positions_m[i] ||
                    (!back.set.positions_m[i].allFinite() && !p.set.positions_m[i].allFinite()));
    ASSERT_EQ(back.set.cameraFromGripperOf.count(10), 1u);
    EXPECT_TRUE(back.set.cameraFromGripperOf.at(10).isApprox(p.set.cameraFromGripperOf.at(10), 1e-15));
    EXPECT_EQ(cv::norm(back.layouts.layouts, p.layouts.layouts, cv::NORM_INF), 0);
    EXPECT_EQ(back.layouts.object, p.layouts.object);
    EXPECT_EQ(back.layouts.view, p.layouts.view);
    EXPECT_EQ(back.layouts.aspect, p.layouts.aspect);
    EXPECT_EQ(back.layouts.unrelatedDistances, p.layouts.unrelatedDistances);
    EXPECT_EQ(featureStoreProblem(path), "");
}

TEST_F(FeatureStoreTest, DescriptorsThatAreNotBytesStayFloats) {
    const PreparedFeatures p = prepared(50, false);
    ASSERT_TRUE(write(path, "k", p));
    PreparedFeatures back;
    ASSERT_TRUE(openFeatureStore(path, "k", back));
    ASSERT_EQ(back.set.descriptors.type(), CV_32F);
    EXPECT_EQ(cv::norm(back.set.descriptors, p.set.descriptors, cv::NORM_INF), 0);
}

TEST_F(FeatureStoreTest, AnotherKeyIsStaleAndAnEmptySetIsKept) {
    ASSERT_TRUE(write(path, "database x revision 3", prepared(20, true)));
    EXPECT_EQ(refusal("database x revision 4"), "stale");
    ASSERT_TRUE(write(path, "empty", prepared(0, true)));
    PreparedFeatures back;
    ASSERT_TRUE(openFeatureStore(path, "empty", back));
    EXPECT_EQ(back.set.descriptors.rows, 0);
}

TEST_F(FeatureStoreTest, EveryCutShortFileIsRefused) {
    ASSERT_TRUE(write(path, "k", prepared(40, true)));
    const std::string whole = bytesOf(path);
    for (size_t keep : {size_t(0), size_t(7), size_t(24), whole.size() / 3, whole.size() / 2, whole.size() - 200, whole.size() - 1}) {
        overwrite(path, whole.substr(0, keep));
        EXPECT_NE(refusal(), "") << "cut to " << keep << " bytes";
    }
    overwrite(path, whole + "trailing");
    EXPECT_NE(refusal(), "") << "bytes after the header";
}

TEST_F(FeatureStoreTest, AnAlteredSectionIsRefusedButAlteredDescriptorsOnlyByTheFullCheck) {
    ASSERT_TRUE(write(path, "k", prepared(40, true)));
    const std::string whole = bytesOf(path);
    // The first section (descriptors) starts at byte 64; the next (negatives) after 40 * 128 bytes.
    std::string descriptors = whole;
    descriptors[64 + 100] ^= 0x01;
    overwrite(path, descriptors);
    PreparedFeatures back;
    EXPECT_TRUE(openFeatureStore(path, "k", back)) << "the bulk is not read on open";
    EXPECT_NE(featureStoreProblem(path), "");
    std::string metadata = whole;
    metadata[64 + 40 * 128 + 64 + 3] ^= 0x10;  // in the negatives or the rows' objects
    overwrite(path, metadata);
    EXPECT_NE(refusal().find("altered"), std::string::npos) << refusal();
}

TEST_F(FeatureStoreTest, AFeatureOfAnObjectThatIsNotThereIsRefused) {
    PreparedFeatures p = prepared(30, true);
    p.set.objectOf.mut(7) = 2;  // two names
    ASSERT_TRUE(write(path, "k", p));
    EXPECT_NE(refusal().find("object 2 of 2"), std::string::npos) << refusal();
}

TEST_F(FeatureStoreTest, ANonRegularFileIsNeverRead) {
    EXPECT_EQ(refusal(), "absent");
    ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
    EXPECT_EQ(refusal(), "absent") << "a FIFO: refused without blocking";
    fs::remove(path);
    fs::create_directories(path);
    EXPECT_EQ(refusal(), "absent") << "a folder";
    fs::remove(path);
    fs::create_symlink("/dev/zero", path);
    EXPECT_EQ(refusal(), "absent") << "a device";
}

TEST_F(FeatureStoreTest, AProcessKeepsItsMappingWhenTheStoreIsReplaced) {
    ASSERT_TRUE(write(path, "k", prepared(60, true)));
    PreparedFeatures first;
    ASSERT_TRUE(openFeatureStore(path, "k", first));
    const cv::Mat before = first.set.descriptors.clone();
    ASSERT_TRUE(write(path, "k2", prepared(10, false)));  // a temporary renamed over it
    EXPECT_EQ(cv::norm(first.set.descriptors, before, cv::NORM_INF), 0);
    EXPECT_EQ(refusal("k"), "stale");
}

TEST_F(FeatureStoreTest, AnUnwritableFolderLeavesNothing) {
    if (::geteuid() == 0) GTEST_SKIP() << "root writes into read-only folders";
    fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_FALSE(write(path, "k", prepared(10, true)));
    fs::permissions(dir, fs::perms::owner_all);
    EXPECT_FALSE(fs::exists(path));
}
