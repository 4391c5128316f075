// Bad input: a clear message naming the file or value, a non-zero exit, no crash.
#include "cli_expect.h"

#include <gtest/gtest.h>

#include <fstream>

using namespace heft::test;
namespace fs = std::filesystem;

namespace {
fs::path smallRecording() {
    auto dir = scratch("err") / "rec";
    auto r = runHeft({"sim-record", "--frames", "2", "--out", dir.string()});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return dir;
}
}  // namespace

TEST(CliErrors, MissingOrUnreadableImages) {
    auto rec = smallRecording();
    auto json = (rec.parent_path() / "o.json").string();
    std::string calib = (rec / "calib.yml").string(), left = (rec / "left/000000.png").string();
    EXPECT_TRUE(refused(runHeft({"stereo-match", "--calib", calib, "--left", "/no/such.png", "--right", left, "--json", json}),
                  "/no/such.png"));
    auto notImage = rec.parent_path() / "text.png";
    std::ofstream(notImage) << "not an image";
    EXPECT_TRUE(refused(runHeft({"stereo-match", "--calib", calib, "--left", left, "--right", notImage.string(), "--json",
                           json}),
                  notImage.string()));
}

TEST(CliErrors, LeftAndRightOfDifferentSizes) {
    auto rec = smallRecording();
    HEFT_SKIP_WITHOUT("stereo/middlebury-motorcycle/im1.png");
    EXPECT_TRUE(refused(runHeft({"stereo-match", "--calib", (rec / "calib.yml").string(), "--left",
                           (rec / "left/000000.png").string(), "--right",
                           shared("stereo/middlebury-motorcycle/im1.png").string(), "--json", (scratch("unused") / "x.json").string()}),
                  "differs"));
}

TEST(CliErrors, MalformedOrUnrectifiableCalibration) {
    auto rec = smallRecording();
    auto bad = rec.parent_path() / "bad.yml";
    std::ofstream(bad) << "%YAML:1.0\nM1: [1, 2\n";
    std::string l = (rec / "left/000000.png").string(), r = (rec / "right/000000.png").string();
    EXPECT_TRUE(refused(runHeft({"stereo-match", "--calib", bad.string(), "--left", l, "--right", r, "--json", (scratch("unused") / "x.json").string()}),
                  bad.string()));
    auto vertical = rec.parent_path() / "vertical.yml";
    std::ofstream(vertical) << "%YAML:1.0\nimage_width: 640\nimage_height: 480\n"
                               "M1: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n  data: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n"
                               "M2: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n  data: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n"
                               "R: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
                               "T: !!opencv-matrix\n  rows: 3\n  cols: 1\n  dt: d\n  data: [0, -0.12, 0]\n";
    EXPECT_TRUE(refused(runHeft({"stereo-match", "--calib", vertical.string(), "--left", l, "--right", r, "--json",
                           (scratch("unused") / "x.json").string()}),
                  "vertical"));
    EXPECT_TRUE(refused(runHeft({"stereo-match", "--calib", "/no/calib.yml", "--left", l, "--right", r, "--json", (scratch("unused") / "x.json").string()}),
                  "/no/calib.yml"));
}

TEST(CliErrors, RecordingWithMissingFrames) {
    auto rec = smallRecording();
    fs::remove(rec / "left/000001.png");
    EXPECT_TRUE(refused(runHeft({"stereo-eval", "--recording", rec.string(), "--json", (rec.parent_path() / "e.json").string()}),
                  "left/000001.png"));
    EXPECT_TRUE(refused(runHeft({"stereo-eval", "--recording", "/no/recording", "--json", (scratch("unused") / "x.json").string()}), "/no/recording"));
}

TEST(CliErrors, BadOptionsAndParameters) {
    EXPECT_TRUE(refused(runHeft({"demo", "--frames", "many"}), "--frames"));
    EXPECT_TRUE(refused(runHeft({"demo", "--bogus"}), "--bogus"));
    EXPECT_TRUE(refused(runHeft({"demo", "--set", "stereo.mode=fancy"}), "stereo.mode"));
    EXPECT_TRUE(refused(runHeft({"demo", "--set", "sim.no_such=1"}), "sim.no_such"));
    EXPECT_TRUE(refused(runHeft({"sim-record", "--frames", "2"}), "--out"));
    auto unknown = runHeft({"frobnicate"});
    EXPECT_EQ(unknown.exitCode, 2);
    EXPECT_NE(unknown.err.find("unknown command"), std::string::npos);
}

TEST(CliErrors, RecordingRefusesToOverwrite) {
    auto rec = smallRecording();
    auto before = fs::file_size(rec / "frames.csv");
    EXPECT_TRUE(refused(runHeft({"sim-record", "--frames", "1", "--out", rec.string()}), "already holds a recording"));
    EXPECT_EQ(fs::file_size(rec / "frames.csv"), before);  // nothing already stored is lost
}

// Options are declared once, in the command table's usage line: every option `heft CMD --help`
// shows is accepted by CMD, an option it does not show is refused, and --set only where a
// pipeline runs.
TEST(CliOptions, EveryOptionInTheHelpIsAcceptedAndNoOther) {
    auto help = runHeft({"help"});
    ASSERT_EQ(help.exitCode, 0);
    std::istringstream lines(help.out);
    int commands = 0, options = 0;
    for (std::string line; std::getline(lines, line);) {
        auto at = line.find("      heft ");
        if (at != 0) continue;
        std::istringstream words(line.substr(11));
        std::string name;
        words >> name;
        if (name == "gui") continue;  // opens a window
        ++commands;
        auto own = runHeft({name, "--help"});
        EXPECT_EQ(own.exitCode, 0) << name;
        EXPECT_NE(own.out.find("usage: heft " + name), std::string::npos) << own.out;
        // A command with sub-commands or a named experiment (db, labels, experiment) takes the first.
        std::vector<std::string> verb;
        std::string rest;
        std::getline(words, rest);
        if (auto first = rest.find_first_not_of(' '); first != std::string::npos && rest[first] != '-' &&
                                                       rest[first] != '[' && rest[first] != '(')
            verb.push_back(rest.substr(first, rest.find_first_of(" |", first) - first));
        words.clear();
        words.str(rest);
        auto with = [&](std::vector<std::string> a) {
            a.insert(a.begin(), verb.begin(), verb.end());
            a.insert(a.begin(), name);
            return a;
        };
        std::set<std::string> seen;
        for (std::string w; words >> w;) {
            auto dash = w.find("--");
            if (dash == std::string::npos) continue;
            std::string opt = w.substr(dash + 2);
            opt = opt.substr(0, opt.find_first_of("])|\""));
            if (opt.empty() || !seen.insert(opt).second) continue;
            ++options;
            // Valued or not, a declared option is never "unknown": the run stops at the next one.
            auto r = runHeft(with({"--" + opt + "=1", "--zz-not-an-option"}));
            EXPECT_EQ(r.exitCode, 2) << name << " --" << opt << ": " << r.err;
            EXPECT_EQ(r.err.find("unknown option --" + opt), std::string::npos) << name << ": " << r.err;
        }
        auto bogus = runHeft(with({"--zz-not-an-option"}));
        EXPECT_NE(bogus.err.find("unknown option --zz-not-an-option"), std::string::npos) << name << ": " << bogus.err;
    }
    EXPECT_GE(commands, 25);
    EXPECT_GE(options, 100);
    // --set belongs to the commands that run a pipeline.
    auto db = runHeft({"db", "info", "x.heftdb", "--set", "sim.seed=2"});
    EXPECT_NE(db.err.find("unknown option --set"), std::string::npos) << db.err;
    auto teach = runHeft({"teach", "--help"});
    EXPECT_NE(teach.out.find("--set name=value"), std::string::npos) << teach.out;
}

// A value a stage would refuse is refused by every pipeline command before any work, exit 2.
TEST(CliOptions, EveryPipelineCommandRefusesABadParameterBeforeWork) {
    for (const char* cmd : {"demo", "sim-record", "stereo-match", "stereo-eval", "stereo-thresholds", "track-thresholds",
                            "record", "track-eval", "train-arm", "teach", "experiment", "learn-image", "recognize",
                            "recognize-eval", "compare", "labels", "extract", "extract-eval", "arm", "arm-server",
                            "rgbd-teach", "rgbd-recognize", "params"}) {
        std::vector<std::string> head{cmd};
        if (std::string(cmd) == "experiment") head.push_back("table1");
        if (std::string(cmd) == "labels") head.push_back("export");
        auto with = [&](std::vector<std::string> a) {
            a.insert(a.begin(), head.begin(), head.end());
            return a;
        };
        auto r = runHeft(with({"--set", "recog.size_check=bogus"}));
        EXPECT_EQ(r.exitCode, 2) << cmd;
        EXPECT_NE(r.err.find("recog.size_check must be one of candidates, match, off"), std::string::npos)
            << cmd << ": " << r.err;
        auto range = runHeft(with({"--set", "sim.width=-5"}));
        EXPECT_NE(range.err.find("sim.width must be in [64, 4096], got -5"), std::string::npos) << cmd << ": " << range.err;
    }
    // Parameters replayed from a file: a stored session's, or `heft params --json`'s.
    auto dir = scratch("params");
    auto list = dir / "p.json";
    ASSERT_EQ(runHeft({"params", "--set", "stereo.mode=improved", "--json", list.string()}).exitCode, 0);
    auto replay = runHeft({"params", "--params", list.string()});
    EXPECT_NE(replay.out.find("stereo.mode = improved"), std::string::npos) << replay.out << replay.err;
    std::ofstream(dir / "bad.json") << R"({"recog.size_check": "bogus"})";
    auto bad = runHeft({"params", "--params", (dir / "bad.json").string()});
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.err.find("bad.json"), std::string::npos) << bad.err;
}

// docs/commands.md is generated from the command table: it must say what the binary says.
TEST(CliOptions, TheCommandReferenceIsTheCommandTable) {
    auto r = runHeft({"help", "--markdown"});
    ASSERT_EQ(r.exitCode, 0);
    std::ifstream in(std::string(HEFT_SOURCE_DIR) + "/docs/commands.md");
    std::stringstream doc;
    doc << in.rdbuf();
    EXPECT_EQ(doc.str(), r.out) << "docs/commands.md is out of date: run `heft help --markdown > docs/commands.md`";
}
