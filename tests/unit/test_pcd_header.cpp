// Heft's PCD header check (core/rgbd/pcd_header.h): every header PCL would crash on, hang on or
// misread is refused with the file named; the real clouds pass.
#include "core/error.h"
#include "core/rgbd/pcd_header.h"
#include "test_support.h"

#include <cstring>

using namespace heft;

namespace {

const std::string kHeader = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z rgba\nSIZE 4 4 4 4\n"
                            "TYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n";

std::string refusal(const std::string& bytes) {
    try {
        checkPcdHeader(bytes, bytes.size(), "c.pcd");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

std::string compressedBlock(uint32_t compressed, uint32_t uncompressed, size_t payload) {
    std::string b(8 + payload, '\x01');
    std::memcpy(b.data(), &compressed, 4);
    std::memcpy(b.data() + 4, &uncompressed, 4);
    return b;
}

}  // namespace

TEST(PcdHeader, AcceptsEachDataKind) {
    auto ascii = kHeader + "DATA ascii\n0 0 1 4278190080\n0.1 0 1 4278190080\n";
    auto h = checkPcdHeader(ascii, ascii.size(), "a.pcd");
    EXPECT_EQ(h.points, 2u);
    EXPECT_EQ(h.pointBytes(), 16u);
    auto binary = kHeader + "DATA binary\n" + std::string(32, '\0');
    EXPECT_EQ(refusal(binary), "");
    auto compressed = kHeader + "DATA binary_compressed\n" + compressedBlock(20, 32, 20);
    EXPECT_EQ(refusal(compressed), "");
}

TEST(PcdHeader, RefusesWhatCrashedOrFooledPcl) {
    struct Case {
        std::string bytes, expect;
    } cases[] = {
        {"", "is empty"},
        {"# .PCD v0.7", "no DATA line"},
        {"\x89PNG\r\n\x1a\n\0\0\0\rIHDR", "not a PCD file"},
        {kHeader.substr(0, 60), "not a PCD file"},
        {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT -1 1 1\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
         "COUNT"},
        {"VERSION 0.7\nFIELDS x y z\nSIZE -4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n", "SIZE"},
        {"VERSION 0.7\nFIELDS x y z\nSIZE 0 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n", "SIZE"},
        {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE U F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
         "'x' must be one 4-byte float"},
        {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
         "FIELDS names 3 fields but SIZE has 4"},
        {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n", "WIDTH x HEIGHT"},
        {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 0\nPOINTS 0\nDATA ascii\n", "POINTS 0"},
        {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nPOINTS 2\nDATA ascii\n1 2 3\n", "truncated"},
        {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2\n", "has 2 values"},
        {kHeader + "DATA binary\n" + std::string(31, '\0'), "truncated"},
        {kHeader + "DATA binary_compressed\n" + compressedBlock(20, 0, 20), "unpacks to 0 bytes"},
        {kHeader + "DATA binary_compressed\n" + compressedBlock(20, 4000000000u, 20), "unpacks to"},
        {kHeader + "DATA binary_compressed\n" + compressedBlock(90, 32, 20), "truncated or corrupt"},
        {kHeader + "DATA binary_compressed\n\x01\x02", "missing"},
        {kHeader + "DATA lzma\n", "not ascii, binary or binary_compressed"},
        {"FIELDS x y z\nFIELDS x y z\n", "appears twice"},
        {kHeader + "DATA binary\n\nVERSION 0.7\nFIELDS " + std::string(40, '\0'), "header lines follow the DATA line"},
    };
    for (const auto& c : cases) {
        std::string why = refusal(c.bytes);
        EXPECT_NE(why.find("c.pcd"), std::string::npos) << "accepted: " << c.bytes.substr(0, 80);
        EXPECT_NE(why.find(c.expect), std::string::npos) << why;
    }
}

TEST(PcdHeader, EveryPrefixOfARealHeaderIsRefusedCleanly) {
    HEFT_REQUIRE_SHARED("pointclouds/milk.pcd");
    std::ifstream in(test::sharedData("pointclouds/milk.pcd"), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    auto full = checkPcdHeader(bytes, bytes.size(), "milk.pcd");
    EXPECT_EQ(full.points, 12575u);
    for (size_t n = 0; n < full.dataOffset + 8; ++n)
        EXPECT_THROW(checkPcdHeader(std::string_view(bytes).substr(0, n), n, "milk.pcd"), Error) << n;
}

TEST(PcdHeader, FilesThatAreNotRegularAreRefused) {
    auto dir = test::scratchDir("pcd-dir");
    EXPECT_THROW(checkPcdFile(dir.string()), Error);
    EXPECT_THROW(checkPcdFile("/dev/null"), Error);
    EXPECT_THROW(checkPcdFile((dir / "missing.pcd").string()), Error);
    for (const char* real : {"pointclouds/milk.pcd", "pointclouds/table_scene_mug_stereo_textured.pcd",
                             "pointclouds/mosd/learn0.pcd"})
        if (std::filesystem::exists(test::sharedData(real))) {
            EXPECT_NO_THROW(checkPcdFile(test::sharedData(real).string()));
        }
}
