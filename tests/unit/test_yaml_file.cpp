// Heft's structure check of YAML before OpenCV parses it (core/io/yaml_file.h): the files Heft
// and the real data sets write pass; what hung or crashed OpenCV's parser is refused by line.
#include "core/error.h"
#include "core/io/yaml_file.h"
#include "test_support.h"

using namespace heft;

TEST(YamlFile, RealFilesPass) {
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(HEFT_SOURCE_DIR) / "resources/scenes"))
        files.push_back(e.path());
    for (const char* rel : {"stereo/opencv-chessboard/left_intrinsics.yml", "stereo/euroc-micro/mav0/cam0/sensor.yaml",
                            "stereo/euroc-micro/mav0/cam1/sensor.yaml"})
        if (std::filesystem::exists(test::sharedData(rel))) files.push_back(test::sharedData(rel));
    ASSERT_FALSE(files.empty());
    for (const auto& f : files) EXPECT_NO_THROW(openYamlFile(f.string(), "test file")) << f;
}

TEST(YamlFile, MalformedStructureIsRefusedByLine) {
    struct Case {
        const char* text;
        const char* expect;
    } cases[] = {
        {"%YAML:1.\n a:[. ,\n   -]\n0\n", "y.yml:2: the first entry is indented"},  // hung OpenCV 4.6
        {"%YAML:1.0\na: 1\n  b: 2\n", "y.yml:3: indented deeper"},
        {"%YAML:1.0\na:\n   b: 1\n  c: 2\n", "y.yml:4: its indentation matches no enclosing entry"},
        {"%YAML:1.0\na: [1, 2\n", "never closed"},
        {"%YAML:1.0\na: 1]\n", "closes nothing"},
        {"%YAML:1.0\na: \"open\n", "not closed on its line"},
        {"%YAML:1.0\na:\n\tb: 1\n", "tab"},
        {"%YAML:1.\n\r a:[. ,\n   -]\n0\n", "control character"},  // hung OpenCV 4.6 too
        {"%YAML:1.0\nM: !!opencv-matrix\n   rows: 100000\n   cols: 100000\n   dt: d\n   data: [ 1. ]\n", "larger than any"},
    };
    for (const auto& c : cases) {
        try {
            checkYamlStructure(c.text, "y.yml");
            ADD_FAILURE() << "accepted: " << c.text;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
        }
    }
    EXPECT_NO_THROW(checkYamlStructure("%YAML:1.0\n---\nM: !!opencv-matrix\n   rows: 1\n   cols: 2\n   dt: d\n"
                                       "   data: [ 1.,\n       2. ]\nlist:\n   - \"a.jpg\"\n   - 'it''s.jpg'\nname: it's\n",
                                       "y.yml"));
}

TEST(YamlFile, NotAFileIsRefused) {
    auto dir = test::scratchDir("yaml");
    EXPECT_THROW(openYamlFile(dir.string(), "calibration file"), Error);
    EXPECT_THROW(openYamlFile((dir / "none.yml").string(), "calibration file"), Error);
    EXPECT_THROW(openYamlFile("/dev/zero", "calibration file"), Error);
}
