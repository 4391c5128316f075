// Merging object databases (issue 41): a merge is idempotent (the same source twice leaves the
// target as once), skips the sessions another process is still writing, and refuses what `db check`
// would; `db check` sees non-finite numbers and text in numeric columns; `db import` names an empty
// image and a key given twice; a descriptor blob of the wrong size is named with its byte count.
#include "core/db/db_json.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/teach/descriptor.h"
#include "test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sqlite3.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

using namespace heft;
using namespace heft::db;
using heft::test::errorOf;
namespace fs = std::filesystem;

namespace {

fs::path scratchDb(const std::string& name) {
    static const fs::path dir = heft::test::scratchDir("db-merge");
    return heft::test::freshDatabasePath(dir, name);
}

std::string slurp(const fs::path& p) { return heft::test::fileBytes(p); }

// A stereo snapshot of n features with whole-number descriptors (stored as bytes).
Snapshot makeSnapshot(int number, int n, unsigned seed, bool armTraining = false) {
    Snapshot s;
    s.number = number, s.frame = 5 * number, s.time_s = 0.2 * number, s.imageSize = {640, 480};
    s.descriptors.create(n, kSiftDescriptorSize, CV_32F);
    cv::RNG rng(seed);
    for (int i = 0; i < n; ++i) {
        for (int k = 0; k < kSiftDescriptorSize; ++k) s.descriptors.at<float>(i, k) = float(rng.uniform(0, 200));
        SnapshotFeature f;
        f.feature.left = cv::KeyPoint(10.f + float(i), 20.f + float(i), 3.5f, 45.f, 0.02f, 1);
        f.feature.right = f.feature.left;
        f.feature.xRight = f.feature.left.pt.x - 30.f;
        f.feature.right.pt.x = f.feature.xRight;
        f.feature.position_m = Eigen::Vector3d(0.01 * i, -0.02, 0.7 + 0.001 * i);
        f.trajectoryId = 1000 + i;
        f.label = armTraining ? (i % 2 ? FeatureLabel::Arm : FeatureLabel::Background) : FeatureLabel(i % 3);
        s.features.push_back(f);
    }
    if (!armTraining) cv::imencode(".jpg", cv::Mat(24, 32, CV_8UC3, cv::Scalar(seed % 255, 80, 160)), s.imageJpeg);
    return s;
}

int64_t session(ObjectDatabase& db, SessionKind kind, const std::string& object, int snapshots, unsigned seed,
                ObjectDatabase::OtherSessions others) {
    int64_t s = db.beginSession(kind, object, "sim seed " + std::to_string(seed), "{}");
    for (int k = 0; k < snapshots; ++k)
        db.addSnapshot(s, makeSnapshot(k, 5, seed * 10 + unsigned(k), kind == SessionKind::ArmTraining));
    db.endSession(s, 10 * snapshots, 4.5, others);
    return s;
}

// The issue's database: the arm trained twice, a cube taught in three sessions (resumed), a test
// image, an experiment result and an RGB-D view.
void fillSource(ObjectDatabase& db) {
    session(db, SessionKind::ArmTraining, "", 2, 1, ObjectDatabase::OtherSessions::Keep);
    session(db, SessionKind::ArmTraining, "", 3, 2, ObjectDatabase::OtherSessions::Keep);
    session(db, SessionKind::ObjectTeaching, "cube", 3, 3, ObjectDatabase::OtherSessions::Replace);
    session(db, SessionKind::ObjectTeaching, "cube", 2, 4, ObjectDatabase::OtherSessions::Join);
    session(db, SessionKind::ObjectTeaching, "cube", 4, 5, ObjectDatabase::OtherSessions::Join);
    TestImage t;
    t.name = "scene";
    t.left = cv::Mat(16, 24, CV_8UC3, cv::Scalar(1, 2, 3));
    t.labels = cv::Mat::zeros(16, 24, CV_8U);
    t.classes[0] = {"background", ""};
    db.addTestImage(t);
    db.addExperiment("fig8", "{}", R"({"x": 1})");
    RgbdViewRecord v;
    v.object = "mug", v.source = "rgbd sim", v.x_m = 0.1, v.y_m = 0.2, v.z_m = 0.9;
    v.gray = cv::Mat(3, 128, CV_32F, cv::Scalar(0.25f)), v.color = cv::Mat(3, 32, CV_32F, cv::Scalar(0.5f));
    db.addRgbdView(v);
}

std::string exported(const fs::path& db, const std::string& name) {
    auto json = db.parent_path() / (name + ".json");
    ObjectDatabase d(db, ObjectDatabase::Access::ReadOnly);
    writeJson(d.contents(), json.string());
    return slurp(json);
}

MergeReport mergeInto(const fs::path& target, const std::vector<fs::path>& sources) {
    std::vector<MergeSource> all;
    for (const auto& s : sources) {
        ObjectDatabase src(s, ObjectDatabase::Access::ReadOnly);
        all.push_back({s.string(), src.contents()});
    }
    ObjectDatabase db(target, ObjectDatabase::Access::ReadWrite);
    return db.merge(all);
}

void rawExec(const fs::path& p, const std::string& sql) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(p.c_str(), &db), SQLITE_OK);
    char* err = nullptr;
    EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
    sqlite3_free(err);
    sqlite3_close(db);
}

bool anyHolds(const std::vector<std::string>& lines, const std::string& a, const std::string& b = "") {
    for (const auto& l : lines)
        if (l.find(a) != std::string::npos && l.find(b) != std::string::npos) return true;
    return false;
}

// A source filled by fillSource and a target that holds one cup session of its own.
std::pair<fs::path, fs::path> sourceAndTarget(const std::string& name) {
    auto b = scratchDb(name + "-b"), a = scratchDb(name + "-a");
    {
        ObjectDatabase db(b, ObjectDatabase::Access::ReadWrite);
        fillSource(db);
    }
    {
        ObjectDatabase db(a, ObjectDatabase::Access::ReadWrite);
        session(db, SessionKind::ObjectTeaching, "cup", 2, 9, ObjectDatabase::OtherSessions::Replace);
    }
    return {b, a};
}

}  // namespace

// Issue 41: a second merge of the same source duplicated every session (23 -> 31 snapshots).
TEST(DbMerge, MergingTheSameSourceTwiceEqualsMergingItOnce) {
    auto [b, a] = sourceAndTarget("twice");
    MergeReport first = mergeInto(a, {b});
    EXPECT_EQ(first.sessions, 5);
    EXPECT_EQ(first.snapshots, 14);
    EXPECT_EQ(first.testImages, 1);
    EXPECT_EQ(first.experiments, 1);
    EXPECT_EQ(first.rgbdViews, 1);
    EXPECT_EQ(first.alreadyHere, 0);
    const std::string once = exported(a, "once");
    int64_t revision = ObjectDatabase(a, ObjectDatabase::Access::ReadOnly).revision();
    MergeReport second = mergeInto(a, {b});
    EXPECT_EQ(second.sessions + second.testImages + second.experiments + second.rgbdViews, 0);
    EXPECT_EQ(second.alreadyHere, 8);
    EXPECT_EQ(exported(a, "twice"), once);
    EXPECT_EQ(ObjectDatabase(a, ObjectDatabase::Access::ReadOnly).revision(), revision) << "nothing was to be committed";
    // The same source given twice in one merge, and a copy of the target's own sessions: nothing new.
    mergeInto(a, {b, b});
    EXPECT_EQ(exported(a, "thrice"), once);
    ObjectDatabase db(a, ObjectDatabase::Access::ReadOnly);
    DatabaseInfo info = db.info();
    EXPECT_EQ(info.sessions, 6);
    EXPECT_EQ(info.snapshots, 16);
    EXPECT_TRUE(db.check().empty());
}

// Relabelled after the merge (refinement, the operator's review): still the same session.
TEST(DbMerge, ASessionChangedInTheTargetAfterTheMergeIsNotCopiedAgain) {
    auto b = scratchDb("relabel-b"), a = scratchDb("relabel-a");
    {
        ObjectDatabase db(b, ObjectDatabase::Access::ReadWrite);
        fillSource(db);
    }
    mergeInto(a, {b});
    {
        ObjectDatabase db(a, ObjectDatabase::Access::ReadWrite);
        auto objects = db.taughtObjects();
        ASSERT_FALSE(objects.empty());
        for (auto& o : objects)
            for (auto& s : o.snapshots)
                for (auto& f : s.features) f.label = FeatureLabel::Background;
        db.updateLabels(objects);
        db.applyReview({{objects[0].snapshots[0].id, {}, true}});
    }
    const std::string before = exported(a, "relabelled");
    EXPECT_EQ(mergeInto(a, {b}).sessions, 0);
    EXPECT_EQ(exported(a, "relabelled-merged"), before);
}

// Issue 41: a session another process is still writing was copied as an empty one.
TEST(DbMerge, ASessionStillBeingWrittenIsSkippedAndCopiedOnceItHasEnded) {
    auto b = scratchDb("live-b"), a = scratchDb("live-a");
    ObjectDatabase writer(b, ObjectDatabase::Access::ReadWrite);  // the teaching process, still running
    session(writer, SessionKind::ArmTraining, "", 2, 1, ObjectDatabase::OtherSessions::Keep);
    int64_t live = writer.beginSession(SessionKind::ObjectTeaching, "cube", "sim", "{}");
    writer.addSnapshot(live, makeSnapshot(0, 5, 70));
    writer.addSnapshot(live, makeSnapshot(1, 5, 71));

    MergeReport r = mergeInto(a, {b});
    EXPECT_EQ(r.sessions, 1);  // the arm training only
    ASSERT_EQ(r.notes.size(), 1u);
    EXPECT_NE(r.notes[0].find("session " + std::to_string(live)), std::string::npos) << r.notes[0];
    EXPECT_NE(r.notes[0].find("has not ended"), std::string::npos) << r.notes[0];
    EXPECT_NE(r.notes[0].find(b.string()), std::string::npos) << r.notes[0];
    {
        ObjectDatabase db(a, ObjectDatabase::Access::ReadOnly);
        EXPECT_EQ(db.info().sessions, 1);
        EXPECT_TRUE(db.objects().empty()) << "an object of which only an unfinished session exists is not copied";
        EXPECT_TRUE(db.armFeatures());
    }
    writer.addSnapshot(live, makeSnapshot(2, 5, 72));
    writer.endSession(live, 30, 4.5, ObjectDatabase::OtherSessions::Replace);
    r = mergeInto(a, {b});
    EXPECT_EQ(r.sessions, 1);
    EXPECT_EQ(r.snapshots, 3);
    EXPECT_TRUE(r.notes.empty());
    const std::string once = exported(a, "live-once");
    EXPECT_EQ(mergeInto(a, {b}).sessions, 0);
    EXPECT_EQ(exported(a, "live-twice"), once);
    ObjectDatabase db(a, ObjectDatabase::Access::ReadOnly);
    ASSERT_TRUE(db.taughtObject("cube"));
    EXPECT_EQ(db.taughtObject("cube")->snapshots.size(), 3u);
}

// Merges while another connection writes snapshots: every merge reads one consistent state, and
// the target never holds the session being written.
TEST(DbMerge, MergesDuringAConcurrentWriterCopyOnlyCompletedSessions) {
    auto b = scratchDb("concurrent-b"), a = scratchDb("concurrent-a");
    {
        ObjectDatabase db(b, ObjectDatabase::Access::ReadWrite);
        session(db, SessionKind::ArmTraining, "", 2, 1, ObjectDatabase::OtherSessions::Keep);
        session(db, SessionKind::ObjectTeaching, "cup", 2, 2, ObjectDatabase::OtherSessions::Replace);
    }
    std::atomic<bool> started{false};
    std::string writerError;
    std::thread writer([&] {
        try {
            ObjectDatabase db(b, ObjectDatabase::Access::ReadWrite, 20000);
            int64_t s = db.beginSession(SessionKind::ObjectTeaching, "cube", "sim", "{}");
            for (int k = 0; k < 40; ++k) {
                db.addSnapshot(s, makeSnapshot(k, 20, 100 + unsigned(k)));
                started = true;
            }
        } catch (const std::exception& e) {
            writerError = e.what();
        }
        started = true;
    });
    while (!started) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    for (int k = 0; k < 5; ++k) {
        MergeReport r = mergeInto(a, {b});
        EXPECT_EQ(r.sessions, k == 0 ? 2 : 0);
        EXPECT_EQ(r.notes.size(), 1u);
    }
    writer.join();
    EXPECT_EQ(writerError, "");
    ObjectDatabase db(a, ObjectDatabase::Access::ReadOnly);
    EXPECT_EQ(db.info().sessions, 2);
    EXPECT_FALSE(db.object("cube"));
    EXPECT_TRUE(db.check().empty());
}

// Sessions that share every field of their identity are counted: both are copied, once.
TEST(DbMerge, TwoIdenticalSessionsInTheSourceAreBothCopiedOnce) {
    auto b = scratchDb("same-b"), a = scratchDb("same-a");
    {
        ObjectDatabase db(b, ObjectDatabase::Access::ReadWrite);
        session(db, SessionKind::ArmTraining, "", 1, 1, ObjectDatabase::OtherSessions::Keep);
        session(db, SessionKind::ObjectTeaching, "cube", 1, 2, ObjectDatabase::OtherSessions::Replace);
    }
    // A copy of the cube session with the same identity (as a quick batch run can make).
    rawExec(b, "INSERT INTO sessions(kind, object_id, source, parameters, started, ended, frames, frame_rate_hz) "
               "SELECT kind, object_id, source, parameters, started, ended, frames, frame_rate_hz FROM sessions WHERE "
               "kind = 'object_teaching'");
    EXPECT_EQ(mergeInto(a, {b}).sessions, 3);
    EXPECT_EQ(mergeInto(a, {b}).sessions, 0);
    EXPECT_EQ(ObjectDatabase(a, ObjectDatabase::Access::ReadOnly).info().sessions, 3);
}

// Issue 41, item 4: `db check` passed z = 1e999 (stored as infinity) and text in numeric columns.
TEST(DbCheck, NonFiniteNumbersAndTextInNumericColumnsAreBrokenRows) {
    auto p = scratchDb("numbers");
    {
        ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite);
        session(db, SessionKind::ObjectTeaching, "cube", 2, 3, ObjectDatabase::OtherSessions::Replace);
        EXPECT_TRUE(db.check().empty());
    }
    rawExec(p, "UPDATE features SET z = 1e999 WHERE id = 2; UPDATE features SET left_x = 'left' WHERE id = 3; "
               "UPDATE features SET angle = -1e999 WHERE id = 4; UPDATE features SET octave = 1.5 WHERE id = 5; "
               "UPDATE snapshots SET time_s = 1e999 WHERE id = 1; UPDATE snapshots SET frame = x'0102' WHERE id = 2; "
               "UPDATE sessions SET frames = 'many';");
    ObjectDatabase db(p, ObjectDatabase::Access::ReadOnly);
    auto problems = db.check();
    EXPECT_TRUE(anyHolds(problems, "features row 2, column z: infinity")) << ::testing::PrintToString(problems);
    EXPECT_TRUE(anyHolds(problems, "features row 3, column left_x: text 'left'")) << ::testing::PrintToString(problems);
    EXPECT_TRUE(anyHolds(problems, "features row 4, column angle: minus infinity")) << ::testing::PrintToString(problems);
    EXPECT_TRUE(anyHolds(problems, "features row 5, column octave: the fraction 1.5")) << ::testing::PrintToString(problems);
    EXPECT_TRUE(anyHolds(problems, "snapshots row 1, column time_s: infinity")) << ::testing::PrintToString(problems);
    EXPECT_TRUE(anyHolds(problems, "snapshots row 2, column frame: a blob of 2 bytes")) << ::testing::PrintToString(problems);
    EXPECT_TRUE(anyHolds(problems, "sessions row 1, column frames: text 'many'")) << ::testing::PrintToString(problems);
    EXPECT_EQ(problems.size(), 7u) << ::testing::PrintToString(problems);
}

// A row the target's invariants reject is refused by the merge, and the target stays as it was
// (`heft db merge` checks each source first and names the broken cell: tests/e2e).
TEST(DbMerge, ASourceWithAnInfiniteCoordinateIsRefusedAndTheTargetUnchanged) {
    auto [b, a] = sourceAndTarget("inf");
    rawExec(b, "UPDATE features SET z = 1e999 WHERE id = (SELECT max(id) FROM features);");
    const std::string before = exported(a, "inf-before");
    std::string e = errorOf([&] { mergeInto(a, {b}); });
    EXPECT_NE(e.find(a.string() + ": nothing was merged"), std::string::npos) << e;
    EXPECT_NE(e.find("3D position"), std::string::npos) << e;
    EXPECT_EQ(exported(a, "inf-after"), before);
}

// Issue 41, item 8: a 256-byte descriptor blob was reported as "a descriptor of 128 values".
TEST(DbCheck, ADescriptorBlobOfTheWrongSizeIsNamedWithItsBytes) {
    auto p = scratchDb("blob");
    {
        ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite);
        session(db, SessionKind::ObjectTeaching, "cube", 1, 3, ObjectDatabase::OtherSessions::Replace);
    }
    rawExec(p, "PRAGMA ignore_check_constraints = ON; UPDATE features SET descriptor = zeroblob(256) WHERE id = 2;");
    ObjectDatabase db(p, ObjectDatabase::Access::ReadOnly);
    auto problems = db.check();
    EXPECT_TRUE(anyHolds(problems, "feature 2: its descriptor blob is 256 bytes", "128")) << ::testing::PrintToString(problems);
    for (const auto& read : std::vector<std::function<void()>>{[&] { db.contents(); }, [&] { db.objectFeatures(); }}) {
        std::string e = errorOf(read);
        EXPECT_NE(e.find(p.string()), std::string::npos) << e;
        EXPECT_NE(e.find("descriptor blob of 256 bytes"), std::string::npos) << e;
        EXPECT_NE(e.find("128 bytes (uint8) or 512 bytes (float32)"), std::string::npos) << e;
    }
}

// Issue 41, item 8: `db import` of a test image with "left_png": "" failed in an OpenCV assertion.
TEST(DbImport, AnEmptyOrUndecodableImageIsNamed) {
    auto src = scratchDb("image-src");
    auto json = src.parent_path() / "image.json";
    {
        ObjectDatabase db(src, ObjectDatabase::Access::ReadWrite);
        fillSource(db);
        writeJson(db.contents(), json.string());
    }
    nlohmann::json good = nlohmann::json::parse(slurp(json));
    auto target = scratchDb("image-target");
    {
        ObjectDatabase db(target, ObjectDatabase::Access::ReadWrite);
        session(db, SessionKind::ObjectTeaching, "cup", 1, 9, ObjectDatabase::OtherSessions::Replace);
    }
    const std::string before = slurp(target);
    struct Case {
        const char* key;
        nlohmann::json value;
        const char* expect;
    } cases[] = {{"left_png", "", "\"left_png\" is empty"},
                 {"left_png", "AAAA", "\"left_png\" (3 bytes) does not decode as a PNG image"},
                 {"left_png", "!!", "\"left_png\" is not base64"},
                 {"right_png", "AAAAAAAA", "\"right_png\" (6 bytes) does not decode"},
                 {"labels_png", 7, "\"labels_png\" must be a base64 PNG"}};
    for (const auto& c : cases) {
        nlohmann::json j = good;
        j["test_images"][0][c.key] = c.value;
        auto bad = src.parent_path() / "bad-image.json";
        std::ofstream(bad) << j.dump();
        std::string e = errorOf([&] {
            ObjectDatabase db(target, ObjectDatabase::Access::ReadWrite);
            db.import(readJson(bad.string()));
        });
        EXPECT_NE(e.find(bad.string() + ": test image 'scene': "), std::string::npos) << c.key << ": " << e;
        EXPECT_NE(e.find(c.expect), std::string::npos) << c.key << ": " << e;
    }
    EXPECT_EQ(slurp(target), before);
    // Straight through the API: a test image without pixels is a Heft error, not an OpenCV one.
    TestImage empty;
    empty.name = "blank";
    DatabaseContents c;
    c.testImages.push_back(empty);
    ObjectDatabase db(target, ObjectDatabase::Access::ReadWrite);
    std::string e = errorOf([&] { db.import(c); });
    EXPECT_NE(e.find("test image 'blank': its left image has no pixels"), std::string::npos) << e;
}

TEST(DbImport, AKeyGivenTwiceAndAnInfiniteNumberAreRefused) {
    auto src = scratchDb("strict-src");
    auto json = src.parent_path() / "strict.json";
    {
        ObjectDatabase db(src, ObjectDatabase::Access::ReadWrite);
        session(db, SessionKind::ObjectTeaching, "cube", 1, 3, ObjectDatabase::OtherSessions::Replace);
        writeJson(db.contents(), json.string());
    }
    std::string text = slurp(json);
    // "kind" given twice in the first session.
    std::string twice = text;
    size_t at = twice.find("\"kind\"");
    ASSERT_NE(at, std::string::npos);
    twice.insert(at, "\"kind\": \"arm_training\", ");
    auto bad = src.parent_path() / "twice.json";
    std::ofstream(bad) << twice;
    std::string e = errorOf([&] { readJson(bad.string()); });
    EXPECT_NE(e.find(bad.string()), std::string::npos) << e;
    EXPECT_NE(e.find("'kind' is given twice"), std::string::npos) << e;
    // z = 1e999: JSON has no infinity, and the parser refuses the number, naming it.
    nlohmann::json j = nlohmann::json::parse(text);
    std::string inf = j.dump();
    const std::string z = "\"position_m\":[";
    at = inf.find(z);
    ASSERT_NE(at, std::string::npos);
    size_t close = inf.find(']', at);
    inf.replace(at, close - at + 1, z + "0.1,0.2,1e999]");
    std::ofstream(bad) << inf;
    e = errorOf([&] { readJson(bad.string()); });
    EXPECT_NE(e.find(bad.string() + " is not a Heft database export: it is not JSON"), std::string::npos) << e;
    EXPECT_NE(e.find("1e999"), std::string::npos) << e;
    // A number a double holds but a position cannot: refused by its entry.
    inf.replace(inf.find("1e999"), 5, "\"far\"");
    std::ofstream(bad) << inf;
    e = errorOf([&] { readJson(bad.string()); });
    EXPECT_NE(e.find("\"position_m\" must be a finite number or null, not \"far\""), std::string::npos) << e;
}
