// `heft db merge`, `db check` and `db import` on what issue 41 found: a second merge of the same
// source duplicated every session, a merge during a teach copied the session being written, check
// passed infinite coordinates and text in numeric columns, import failed in OpenCV on an empty
// image, and a descriptor blob of the wrong size was named by a value count it does not have.
#include "cli_expect.h"

#include "core/db/object_database.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <signal.h>
#include <spawn.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <fcntl.h>

#include <chrono>
#include <fstream>
#include <thread>

extern char** environ;

using namespace heft::test;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {




void run(const std::vector<std::string>& args) {
    auto r = runHeft(args);
    ASSERT_EQ(r.exitCode, 0) << args[0] << ": " << r.err;
}

std::string exportOf(const fs::path& db, const std::string& name) {
    auto json = db.parent_path() / (name + ".json");
    auto r = runHeft({"db", "export", db.string(), "--json", json.string()});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return bytesOf(json);
}

json infoOf(const fs::path& db) {
    auto out = db.parent_path() / "info.json";
    auto r = runHeft({"db", "info", db.string(), "--json", out.string()});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return r.exitCode == 0 ? readJson(out) : json::object();
}

// An arm database trained once (2 snapshots), copied for each test that needs one.
fs::path trainedArm() {
    static fs::path db = [] {
        auto p = scratch("db-merge-arm") / "arm.heftdb";
        auto r = runHeft({"train-arm", "--db", p.string(), "--snapshots", "2"});
        EXPECT_EQ(r.exitCode, 0) << r.err;
        return p;
    }();
    return db;
}

// heft running in the background, its output in files.
class Background {
public:
    Background(const std::vector<std::string>& args, const fs::path& dir) {
        std::vector<std::string> all{HEFT_EXECUTABLE};
        all.insert(all.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (auto& a : all) argv.push_back(a.data());
        argv.push_back(nullptr);
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
        posix_spawn_file_actions_addopen(&fa, 1, (dir / "bg-out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_addopen(&fa, 2, (dir / "bg-err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (posix_spawn(&pid_, HEFT_EXECUTABLE, &fa, nullptr, argv.data(), environ) != 0) pid_ = -1;
        posix_spawn_file_actions_destroy(&fa);
        err_ = dir / "bg-err";
    }
    ~Background() {
        if (pid_ > 0) {
            kill(pid_, SIGCONT);
            kill(pid_, SIGKILL);
            wait();
        }
    }
    bool started() const { return pid_ > 0; }
    bool running() {
        if (pid_ <= 0) return false;
        int status = 0;
        pid_t r = waitpid(pid_, &status, WNOHANG);
        if (r == 0) return true;
        code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), pid_ = -1;
        return false;
    }
    void stop() { kill(pid_, SIGSTOP); }
    void resume() { kill(pid_, SIGCONT); }
    int wait() {
        if (pid_ > 0) {
            int status = 0;
            waitpid(pid_, &status, 0);
            code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), pid_ = -1;
        }
        return code_;
    }
    std::string err() const { return bytesOf(err_); }

private:
    pid_t pid_ = -1;
    int code_ = -1;
    fs::path err_;
};

// The snapshots stored so far of `object`'s session that has not ended (0: none such).
int64_t unfinishedSnapshots(const fs::path& db, const std::string& object) {
    try {
        heft::db::ObjectDatabase d(db.string(), heft::db::ObjectDatabase::Access::ReadOnly);
        for (const auto& s : d.sessions(true))
            if (s.object == object && !s.complete()) return int64_t(s.snapshots.size());
    } catch (const std::exception&) {
        // between the writer's commits nothing is wrong; read again
    }
    return 0;
}

}  // namespace

// Issue 41: a cube of 3 sessions and the arm trained twice; merged twice, 23 -> 31 snapshots.
TEST(CliDbMerge, MergingTheSameSourceTwiceEqualsMergingItOnce) {
    auto dir = scratch("db-merge-twice");
    auto b = dir / "b.heftdb", a = dir / "a.heftdb";
    run({"train-arm", "--db", b.string(), "--snapshots", "2"});
    run({"train-arm", "--db", b.string(), "--snapshots", "2"});
    run({"teach", "--object", "cube", "--db", b.string(), "--snapshots", "2"});
    for (int k = 0; k < 2; ++k) run({"teach", "--object", "cube", "--db", b.string(), "--snapshots", "2", "--resume"});
    const json source = infoOf(b);
    ASSERT_EQ(source["sessions"], 5);
    auto first = runHeft({"db", "merge", a.string(), b.string()});
    ASSERT_EQ(first.exitCode, 0) << first.err;
    EXPECT_NE(first.out.find("5 sessions"), std::string::npos) << first.out;
    const std::string once = exportOf(a, "once");
    EXPECT_EQ(infoOf(a)["snapshots"], source["snapshots"]);
    auto second = runHeft({"db", "merge", a.string(), b.string()});
    ASSERT_EQ(second.exitCode, 0) << second.err;
    EXPECT_NE(second.out.find("0 sessions (0 snapshots)"), std::string::npos) << second.out;
    EXPECT_NE(second.out.find("5 already there"), std::string::npos) << second.out;
    EXPECT_EQ(exportOf(a, "twice"), once);
    EXPECT_EQ(infoOf(a)["snapshots"], source["snapshots"]);
    // Exported and imported elsewhere, then merged into the first: still nothing new.
    auto c = dir / "c.heftdb";
    run({"db", "import", c.string(), "--json", (dir / "once.json").string()});
    ASSERT_EQ(runHeft({"db", "merge", a.string(), c.string()}).exitCode, 0);
    EXPECT_EQ(exportOf(a, "thrice"), once);
    EXPECT_EQ(runHeft({"db", "check", a.string()}).exitCode, 0);
}

// Issue 41: a merge while a teach writes B copied the session being written, as an empty one.
TEST(CliDbMerge, AMergeWhileATeachWritesTheSourceCopiesOnlyItsCompletedSessions) {
    auto dir = scratch("db-merge-live");
    auto b = dir / "b.heftdb", a = dir / "a.heftdb";
    fs::copy_file(trainedArm(), b);
    Background teach({"teach", "--object", "cube", "--db", b.string(), "--snapshots", "4"}, dir);
    ASSERT_TRUE(teach.started());
    // Held still once its first snapshot is committed: the merge runs mid-session, every time.
    auto until = std::chrono::steady_clock::now() + std::chrono::minutes(3);
    while (teach.running() && unfinishedSnapshots(b, "cube") == 0 && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_TRUE(teach.running()) << "the teach ended before its first snapshot was seen: " << teach.err();
    teach.stop();
    ASSERT_GT(unfinishedSnapshots(b, "cube"), 0);
    auto during = runHeft({"db", "merge", a.string(), b.string()});
    teach.resume();
    ASSERT_EQ(during.exitCode, 0) << during.err;
    EXPECT_NE(during.out.find("has not ended"), std::string::npos) << during.out;
    EXPECT_NE(during.out.find("not copied"), std::string::npos) << during.out;
    EXPECT_NE(during.out.find("object_teaching of 'cube'"), std::string::npos) << during.out;
    json info = infoOf(a);
    EXPECT_EQ(info["sessions"], 1) << "only the arm training had ended";
    EXPECT_EQ(info["objects"], 0);
    EXPECT_EQ(info["incomplete_sessions"], 0);
    EXPECT_EQ(info["snapshots"], infoOf(trainedArm())["snapshots"]);
    ASSERT_EQ(teach.wait(), 0) << teach.err();
    // Once the teach has ended, the next merge copies its session, whole; the one after, nothing.
    auto after = runHeft({"db", "merge", a.string(), b.string()});
    ASSERT_EQ(after.exitCode, 0) << after.err;
    EXPECT_EQ(after.out.find("has not ended"), std::string::npos) << after.out;
    info = infoOf(a);
    EXPECT_EQ(info["sessions"], 2);
    EXPECT_EQ(info["snapshots"], infoOf(b)["snapshots"]);
    const std::string once = exportOf(a, "once");
    ASSERT_EQ(runHeft({"db", "merge", a.string(), b.string()}).exitCode, 0);
    EXPECT_EQ(exportOf(a, "twice"), once);
    EXPECT_EQ(runHeft({"db", "check", a.string()}).exitCode, 0);
}

// Issue 41, item 4: infinite coordinates and text in numeric columns pass `db check`; export
// writes null for them and import or merge refuse the result without naming the row.
TEST(CliDbMerge, CheckNamesNonFiniteAndTextCellsAndMergeRefusesTheSource) {
    auto dir = scratch("db-merge-numbers");
    auto a = dir / "a.heftdb";
    fs::copy_file(trainedArm(), a);
    const std::string target = bytesOf(a);
    struct Case {
        const char* what;
        const char* update;
        const char* expect;
    } cases[] = {
        {"z = 1e999", "UPDATE features SET z = 1e999 WHERE id = 3", "features row 3, column z: infinity"},
        {"left_x text", "UPDATE features SET left_x = 'ten' WHERE id = 4", "features row 4, column left_x: text 'ten'"},
        {"time_s text", "UPDATE snapshots SET time_s = 'soon' WHERE id = 1", "snapshots row 1, column time_s: text 'soon'"},
        {"frames blob", "UPDATE sessions SET frames = x'00'", "sessions row 1, column frames: a blob of 1 bytes"},
    };
    for (const auto& c : cases) {
        auto b = dir / "b.heftdb";
        fs::remove(b);
        fs::copy_file(trainedArm(), b);
        sql(b, c.update);
        auto check = runHeft({"db", "check", b.string()});
        EXPECT_EQ(check.exitCode, 1) << c.what;
        EXPECT_NE(check.err.find(c.expect), std::string::npos) << c.what << ": " << check.err;
        auto merge = runHeft({"db", "merge", a.string(), b.string()});
        EXPECT_TRUE(refused(merge, b.string())) << c.what;
        EXPECT_NE(merge.err.find(c.expect), std::string::npos) << c.what << ": " << merge.err;
        EXPECT_EQ(bytesOf(a), target) << c.what << ": the target changed";
        auto fresh = dir / "fresh.heftdb";
        EXPECT_TRUE(refused(runHeft({"db", "merge", fresh.string(), b.string()}), "nothing was merged")) << c.what;
        EXPECT_FALSE(fs::exists(fresh)) << c.what << ": a target was created";
    }
}

// Issue 41, item 8: a 256-byte descriptor blob was "a descriptor of 128 values".
TEST(CliDbMerge, ADescriptorBlobOfTheWrongSizeIsNamedWithItsBytes) {
    auto dir = scratch("db-merge-blob");
    auto b = dir / "b.heftdb";
    fs::copy_file(trainedArm(), b);
    sql(b, "PRAGMA ignore_check_constraints = ON; UPDATE features SET descriptor = zeroblob(256) WHERE id = 2;");
    auto check = runHeft({"db", "check", b.string()});
    EXPECT_EQ(check.exitCode, 1);
    EXPECT_NE(check.err.find("feature 2: its descriptor blob is 256 bytes"), std::string::npos) << check.err;
    auto e = runHeft({"db", "export", b.string(), "--json", (dir / "x.json").string()});
    EXPECT_TRUE(refused(e, "descriptor blob of 256 bytes; Heft stores a 128-value descriptor in 128 bytes (uint8) or 512 "
                           "bytes (float32)"));
    EXPECT_NE(e.err.find(b.string()), std::string::npos) << e.err;
    EXPECT_EQ(e.err.find("a descriptor of 128 values"), std::string::npos) << e.err;
    EXPECT_FALSE(fs::exists(dir / "x.json"));
}

// Issue 41, item 8: `db import` of a test image with "left_png": "" failed in an OpenCV assertion;
// and a key given twice was read as its last value.
TEST(CliDbMerge, ImportNamesAnEmptyImageAndAKeyGivenTwice) {
    auto dir = scratch("db-merge-import");
    cv::Mat image(24, 32, CV_8UC3);
    cv::randu(image, 0, 255);
    cv::imwrite((dir / "scene.png").string(), image);
    auto testset = dir / "testset.heftdb";
    run({"labels", "add", "--db", testset.string(), "--image", (dir / "scene.png").string()});
    auto exported = dir / "e.json";
    run({"db", "export", testset.string(), "--json", exported.string()});
    const json good = readJson(exported);
    ASSERT_EQ(good["test_images"].size(), 1u);
    const std::string name = good["test_images"][0]["name"].get<std::string>();
    auto target = dir / "target.heftdb";
    fs::copy_file(trainedArm(), target);
    const std::string before = bytesOf(target);
    auto bad = dir / "bad.json";
    {
        json j = good;
        j["test_images"][0]["left_png"] = "";
        std::ofstream(bad) << j.dump();
        auto r = runHeft({"db", "import", target.string(), "--json", bad.string()});
        EXPECT_TRUE(refused(r, bad.string() + ": test image '" + name + "': \"left_png\" is empty"));
        EXPECT_EQ(r.err.find("OpenCV"), std::string::npos) << r.err;
        EXPECT_EQ(bytesOf(target), before);
    }
    {
        json j = good;
        j["test_images"][0]["left_png"] = "AAAAAAAA";
        std::ofstream(bad) << j.dump();
        auto r = runHeft({"db", "import", target.string(), "--json", bad.string()});
        EXPECT_TRUE(refused(r, "\"left_png\" (6 bytes) does not decode as a PNG image"));
        EXPECT_EQ(bytesOf(target), before);
    }
    {
        std::string text = good.dump();
        size_t at = text.find("\"name\":");
        ASSERT_NE(at, std::string::npos);
        text.insert(at, "\"name\":\"other\",");
        std::ofstream(bad) << text;
        auto r = runHeft({"db", "import", target.string(), "--json", bad.string()});
        EXPECT_TRUE(refused(r, bad.string() + ": the key 'name' is given twice"));
        EXPECT_EQ(bytesOf(target), before);
    }
    ASSERT_EQ(runHeft({"db", "import", target.string(), "--json", exported.string()}).exitCode, 0);
}
