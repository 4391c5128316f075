// The SQLite object database: round trips, one transaction per write, refusals that leave the
// file untouched, forward migrations from every earlier schema version, check, export/import.
#include "core/db/db_json.h"
#include "core/db/object_database.h"
#include "core/db/schema.h"
#include "core/error.h"
#include "db_fixtures.h"
#include "teach_fixtures.h"
#include "test_support.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>

using namespace heft;
using namespace heft::db;
using heft::test::fillTaught;
using heft::test::makeSnapshot;
using heft::test::errorOf;
namespace fs = std::filesystem;

namespace {

fs::path scratchDb(const std::string& name) {
    static const fs::path dir = heft::test::scratchDir("db");
    return heft::test::freshDatabasePath(dir, name);
}

std::string slurp(const fs::path& p) { return heft::test::fileBytes(p); }

void expectSameSnapshot(const Snapshot& a, const Snapshot& b) {
    ASSERT_EQ(a.features.size(), b.features.size());
    EXPECT_EQ(a.number, b.number);
    EXPECT_EQ(a.frame, b.frame);
    EXPECT_EQ(a.imageSize, b.imageSize);
    EXPECT_EQ(a.imageJpeg, b.imageJpeg);
    EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_INF), 0.0);
    for (size_t i = 0; i < a.features.size(); ++i) {
        const auto &x = a.features[i], &y = b.features[i];
        EXPECT_EQ(x.label, y.label);
        EXPECT_EQ(x.trajectoryId, y.trajectoryId);
        EXPECT_FLOAT_EQ(x.feature.left.pt.x, y.feature.left.pt.x);
        EXPECT_FLOAT_EQ(x.feature.xRight, y.feature.xRight);
        EXPECT_FLOAT_EQ(x.feature.left.angle, y.feature.left.angle);
        EXPECT_EQ(x.feature.left.octave, y.feature.left.octave);
        EXPECT_NEAR((x.feature.position_m - y.feature.position_m).norm(), 0.0, 1e-12);
        EXPECT_EQ(x.armMatch, y.armMatch);
        EXPECT_EQ(x.pathKept, y.pathKept);
        EXPECT_FLOAT_EQ(x.armRatio, y.armRatio);
        EXPECT_EQ(x.trajectoryVotes, y.trajectoryVotes);
    }
}

void rawExec(const fs::path& p, const std::string& sql) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(p.c_str(), &db), SQLITE_OK);
    char* err = nullptr;
    EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
    sqlite3_free(err);
    sqlite3_close(db);
}

}  // namespace

TEST(ObjectDatabase, SnapshotsRoundTripExactly) {
    auto p = scratchDb("roundtrip");
    Snapshot original = makeSnapshot(0, 12, 3);
    {
        ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite);
        int64_t s = db.beginSession(SessionKind::ObjectTeaching, "mug", "test", R"({"a": 1})");
        db.addSnapshot(s, original);
        db.endSession(s, 10, 4.5, ObjectDatabase::OtherSessions::Replace);
    }
    ObjectDatabase db(p, ObjectDatabase::Access::ReadOnly);
    auto objects = db.taughtObjects();
    ASSERT_EQ(objects.size(), 1u);
    EXPECT_EQ(objects[0].name, "mug");
    ASSERT_EQ(objects[0].snapshots.size(), 1u);
    expectSameSnapshot(objects[0].snapshots[0], original);
    EXPECT_GT(objects[0].snapshots[0].id, 0);
    EXPECT_TRUE(db.check().empty());
    auto sessions = db.sessions(false);
    ASSERT_EQ(sessions.size(), 1u);
    EXPECT_EQ(sessions[0].parameters, R"({"a": 1})");
    EXPECT_TRUE(sessions[0].complete());
}

// What a feature store is keyed by (issue 44): changed by every write, never shared with another database.
TEST(ObjectDatabase, IdentityChangesWithEveryWriteAndDiffersBetweenDatabases) {
    auto a = scratchDb("identity_a"), b = scratchDb("identity_b");
    ObjectDatabase::Identity first, second;
    {
        ObjectDatabase db(a, ObjectDatabase::Access::ReadWrite);
        first = db.identity();
        int64_t s = db.beginSession(SessionKind::ObjectTeaching, "mug", "test", "{}");
        db.addSnapshot(s, makeSnapshot(0, 12, 3));
        db.endSession(s, 10, 4.5, ObjectDatabase::OtherSessions::Replace);
        second = db.identity();
        EXPECT_FALSE(second.id.empty());
        EXPECT_NE(second, first);
        EXPECT_GT(second.lastFeature, 0);
        EXPECT_GT(second.lastSnapshot, 0);
        db.renameObject("mug", "cup");
        const auto third = db.identity();
        EXPECT_EQ(third.id, second.id) << "the id stays";
        EXPECT_GT(third.revision, second.revision);
    }
    ObjectDatabase other(b, ObjectDatabase::Access::ReadWrite);
    int64_t s = other.beginSession(SessionKind::ObjectTeaching, "mug", "test", "{}");
    other.addSnapshot(s, makeSnapshot(0, 12, 3));
    other.endSession(s, 10, 4.5, ObjectDatabase::OtherSessions::Replace);
    EXPECT_NE(other.identity().id, second.id);
    EXPECT_EQ(ObjectDatabase(a, ObjectDatabase::Access::ReadOnly).identity().id, second.id);
}

TEST(ObjectDatabase, NonIntegralDescriptorsAreStoredAsFloats) {
    auto p = scratchDb("floats");
    Snapshot s = makeSnapshot(0, 3, 1);
    s.descriptors.at<float>(1, 5) = 12.25f;
    {
        ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite);
        int64_t id = db.beginSession(SessionKind::ObjectTeaching, "o", "test", "{}");
        db.addSnapshot(id, s);
        db.endSession(id, 1, 1, ObjectDatabase::OtherSessions::Replace);
    }
    ObjectDatabase db(p, ObjectDatabase::Access::ReadOnly);
    EXPECT_FLOAT_EQ(db.taughtObjects()[0].snapshots[0].descriptors.at<float>(1, 5), 12.25f);
}

TEST(ObjectDatabase, IncompleteSessionsAreKeptButNotTaught) {
    auto p = scratchDb("incomplete");
    ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite);
    int64_t s = db.beginSession(SessionKind::ObjectTeaching, "mug", "test", "{}");
    db.addSnapshot(s, makeSnapshot(0, 4, 1));
    // Killed here: the snapshot is committed, the session is not complete.
    EXPECT_FALSE(db.taught("mug"));
    EXPECT_TRUE(db.taughtObjects().empty());
    EXPECT_EQ(db.info().incompleteSessions, 1);
    EXPECT_EQ(db.info().snapshots, 1);
    // A new session replaces it when it ends.
    fillTaught(db, "mug", 2, 5);
    EXPECT_TRUE(db.taught("mug"));
    EXPECT_EQ(db.info().sessions, 1);
    EXPECT_EQ(db.taughtObjects()[0].snapshots.size(), 2u);
    EXPECT_TRUE(db.check().empty());
}

TEST(ObjectDatabase, ArmDatabaseIsTheLastCompleteTraining) {
    auto p = scratchDb("arm");
    ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite);
    EXPECT_FALSE(db.armFeatures());
    int64_t s = db.beginSession(SessionKind::ArmTraining, "", "rig", "{}");
    db.addSnapshot(s, makeSnapshot(0, 9, 2, true));
    EXPECT_FALSE(db.armFeatures());  // not until the session ends
    db.endSession(s, 5, 4.5, ObjectDatabase::OtherSessions::Keep);
    auto arm = db.armFeatures();
    ASSERT_TRUE(arm);
    EXPECT_EQ(arm->descriptors.rows, 3);  // labels cycle arm/object/background: features 0, 3, 6
    EXPECT_EQ(arm->source, "rig");
    EXPECT_EQ(db.info().armFeatures, 3);
    EXPECT_THROW(db.beginSession(SessionKind::ArmTraining, "mug", "rig", "{}"), Error);
}

TEST(ObjectDatabase, UpdateLabelsAndObjectFeatures) {
    auto p = scratchDb("labels");
    ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite);
    fillTaught(db, "a", 2, 6);
    fillTaught(db, "b", 1, 6);
    int64_t before = db.revision();
    auto objects = db.taughtObjects();
    objects[0].snapshots[0].features[1].label = FeatureLabel::Arm;  // was object
    objects[0].snapshots[0].features[1].refinedAway = true;
    db.updateLabels(objects);
    EXPECT_GT(db.revision(), before);
    auto again = db.taughtObjects();
    EXPECT_EQ(again[0].snapshots[0].features[1].label, FeatureLabel::Arm);
    EXPECT_TRUE(again[0].snapshots[0].features[1].refinedAway);
    ObjectFeatureSet set = db.objectFeatures();
    // Object-labelled features: ordinals 1 and 4 of 6 per snapshot, minus the one relabelled.
    EXPECT_EQ(set.descriptors.rows, 2 * 2 + 2 - 1);
    EXPECT_EQ(set.objectNames, (std::vector<std::string>{"a", "b"}));
    EXPECT_EQ(set.objectOf.back(), 1);
}

TEST(ObjectDatabase, RefusesAFileThatIsNotSqliteWithoutTouchingIt) {
    auto p = scratchDb("text");
    std::ofstream(p) << "my notes, not a database\n";
    std::string e = errorOf([&] { ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite); });
    EXPECT_NE(e.find("not an SQLite database"), std::string::npos) << e;
    EXPECT_EQ(slurp(p), "my notes, not a database\n");
    EXPECT_FALSE(fs::exists(p.string() + "-wal"));
}

TEST(ObjectDatabase, RefusesAForeignSqliteFile) {
    auto p = scratchDb("foreign");
    rawExec(p, "CREATE TABLE contacts(name TEXT); INSERT INTO contacts VALUES('x');");
    std::string before = slurp(p);
    std::string e = errorOf([&] { ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite); });
    EXPECT_NE(e.find("not a Heft database"), std::string::npos) << e;
    EXPECT_EQ(slurp(p), before);
}

TEST(ObjectDatabase, RefusesANewerSchema) {
    auto p = scratchDb("newer");
    { ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite); }
    rawExec(p, "PRAGMA user_version = " + std::to_string(currentSchemaVersion() + 1));
    std::string e = errorOf([&] { ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite); });
    EXPECT_NE(e.find("newer Heft"), std::string::npos) << e;
}

TEST(ObjectDatabase, ALockedDatabaseIsRefusedAfterTheBusyTimeout) {
    auto p = scratchDb("locked");
    { ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite); }
    sqlite3* other = nullptr;
    ASSERT_EQ(sqlite3_open(p.c_str(), &other), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(other, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
    ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite, 200);
    auto t0 = std::chrono::steady_clock::now();
    std::string e = errorOf([&] { db.beginSession(SessionKind::ObjectTeaching, "mug", "t", "{}"); });
    double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_NE(e.find("locked by another writer"), std::string::npos) << e;
    EXPECT_GE(waited, 0.15);
    sqlite3_exec(other, "ROLLBACK", nullptr, nullptr, nullptr);
    sqlite3_close(other);
    EXPECT_NO_THROW(db.beginSession(SessionKind::ObjectTeaching, "mug", "t", "{}"));
}

TEST(ObjectDatabase, ReadOnlyNeedsAnExistingDatabase) {
    auto p = scratchDb("missing");
    std::string e = errorOf([&] { ObjectDatabase db(p, ObjectDatabase::Access::ReadOnly); });
    EXPECT_NE(e.find("no such database"), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(p));
}

// A database written at every earlier schema version opens, migrates and keeps its data.
TEST(ObjectDatabase, MigratesForwardFromEveryEarlierVersion) {
    for (int v = 1; v < currentSchemaVersion(); ++v) {
        auto p = scratchDb("v" + std::to_string(v));
        std::string sql = "PRAGMA application_id = " + std::to_string(kApplicationId) + ";";
        for (int k = 0; k < v; ++k) sql += std::string(migrations()[size_t(k)]);
        sql += "PRAGMA user_version = " + std::to_string(v) + ";";
        // Data as a version-1 Heft wrote it.
        sql += "INSERT INTO meta VALUES('revision', '3');"
               "INSERT INTO objects(name, created) VALUES('old', '2026-01-01T00:00:00Z');"
               "INSERT INTO sessions(kind, object_id, started, ended) VALUES('object_teaching', 1, "
               "'2026-01-01T00:00:00Z', '2026-01-01T00:01:00Z');"
               "INSERT INTO snapshots(session_id, number, frame, time_s) VALUES(1, 0, 0, 0);"
               "INSERT INTO features(snapshot_id, ordinal, label, left_x, left_y, size, angle, octave, response, x, "
               "y, z, descriptor, descriptor_len) VALUES(1, 0, 1, 1, 2, 3, 4, 0, 0.1, 0, 0, 0.7, zeroblob(128), 128);";
        rawExec(p, sql);
        std::string e = errorOf([&] { ObjectDatabase db(p, ObjectDatabase::Access::ReadOnly); });
        EXPECT_NE(e.find("heft db migrate"), std::string::npos) << e;
        ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite);
        EXPECT_EQ(db.schemaVersion(), currentSchemaVersion()) << "from version " << v;
        EXPECT_TRUE(db.check().empty()) << "from version " << v;
        auto objects = db.taughtObjects();
        ASSERT_EQ(objects.size(), 1u);
        EXPECT_EQ(objects[0].snapshots[0].features.size(), 1u);
        EXPECT_NO_THROW(db.addExperiment("after-migration", "{}", "{}"));
        // An old snapshot has no gripper pose; one taught after the migration keeps its pose.
        EXPECT_FALSE(objects[0].snapshots[0].cameraFromGripper) << "from version " << v;
        EXPECT_TRUE(db.objectFeatures().cameraFromGripperOf.empty());
    }
}

TEST(ObjectDatabase, GripperPosesRoundTripThroughTheFileAndTheJsonExport) {
    auto p = scratchDb("poses");
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::AngleAxisd(1.2, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
    pose.translation() = Eigen::Vector3d(0.05, -0.1, 0.72);
    auto samePose = [&](const Eigen::Isometry3d& T) { return (T.matrix() - pose.matrix()).norm() < 1e-12; };
    {
        ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite);
        int64_t s = db.beginSession(SessionKind::ObjectTeaching, "turned", "test", "{}");
        Snapshot posed = makeSnapshot(0, 6, 11);
        posed.cameraFromGripper = pose;
        db.addSnapshot(s, posed);
        db.addSnapshot(s, makeSnapshot(1, 6, 12));  // no pose (a source without an arm)
        db.endSession(s, 10, 15, ObjectDatabase::OtherSessions::Replace);
    }
    ObjectDatabase db(p, ObjectDatabase::Access::ReadOnly);
    auto objects = db.taughtObjects();
    ASSERT_EQ(objects.size(), 1u);
    ASSERT_TRUE(objects[0].snapshots[0].cameraFromGripper);
    EXPECT_TRUE(samePose(*objects[0].snapshots[0].cameraFromGripper));
    EXPECT_FALSE(objects[0].snapshots[1].cameraFromGripper);
    ObjectFeatureSet set = db.objectFeatures();
    ASSERT_EQ(set.cameraFromGripperOf.size(), 1u);
    EXPECT_TRUE(samePose(set.cameraFromGripperOf.begin()->second));
    // Exported and imported into a fresh database: the pose comes along.
    auto json = scratchDb("poses-export").string() + ".json";
    writeJson(db.contents(), json);
    auto q = scratchDb("poses-import");
    {
        ObjectDatabase fresh(q, ObjectDatabase::Access::ReadWrite);
        fresh.import(readJson(json));
    }
    ObjectDatabase imported(q, ObjectDatabase::Access::ReadOnly);
    auto back = imported.taughtObjects();
    ASSERT_EQ(back.size(), 1u);
    ASSERT_TRUE(back[0].snapshots[0].cameraFromGripper);
    EXPECT_TRUE((back[0].snapshots[0].cameraFromGripper->matrix() - pose.matrix()).norm() < 1e-9);
    EXPECT_FALSE(back[0].snapshots[1].cameraFromGripper);
}

TEST(ObjectDatabase, CheckFindsBrokenInvariants) {
    auto p = scratchDb("broken");
    {
        ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite);
        fillTaught(db, "a", 3, 4);
    }
    rawExec(p, "PRAGMA foreign_keys = ON; DELETE FROM snapshots WHERE number = 1; UPDATE features SET z = NULL WHERE id = 2;");
    ObjectDatabase db(p, ObjectDatabase::Access::ReadOnly);
    auto problems = db.check();
    ASSERT_EQ(problems.size(), 2u) << ::testing::PrintToString(problems);
    EXPECT_NE(problems[0].find("snapshot numbers"), std::string::npos) << problems[0];
    EXPECT_NE(problems[1].find("without a 3D position"), std::string::npos) << problems[1];
}

TEST(ObjectDatabase, TestImagesWithLabels) {
    auto p = scratchDb("testimages");
    ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite);
    TestImage t;
    t.name = "scene 1";
    t.left = cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 20, 30));
    t.labels = cv::Mat::zeros(48, 64, CV_8U);
    t.labels(cv::Rect(5, 5, 10, 10)) = 2;
    t.classes[2] = {"object", "mug"};
    db.addTestImage(t);
    EXPECT_THROW(db.addTestImage(t), Error);  // the name is taken
    TestImage wrong = t;
    wrong.name = "scene 2";
    wrong.labels = cv::Mat::zeros(10, 10, CV_8U);
    std::string e = errorOf([&] { db.addTestImage(wrong); });
    EXPECT_NE(e.find("label mask is 10x10"), std::string::npos) << e;
    auto images = db.testImages();
    ASSERT_EQ(images.size(), 1u);
    EXPECT_EQ(images[0].labels.at<uint8_t>(7, 7), 2);
    EXPECT_EQ(images[0].classes.at(2).object, "mug");
    EXPECT_TRUE(db.check().empty());
}

TEST(ObjectDatabase, JsonExportImportAndMergeKeepEverything) {
    auto a = scratchDb("export-a");
    auto json = a.string() + ".json";
    {
        ObjectDatabase db(a, ObjectDatabase::Access::ReadWrite);
        int64_t s = db.beginSession(SessionKind::ArmTraining, "", "rig", "{}");
        db.addSnapshot(s, makeSnapshot(0, 6, 9, true));
        db.endSession(s, 5, 4.5, ObjectDatabase::OtherSessions::Keep);
        fillTaught(db, "mug", 2, 5);
        db.addExperiment("fig8", "{}", R"({"x": 1})");
        writeJson(db.contents(), json);
    }
    auto b = scratchDb("export-b");
    {
        ObjectDatabase db(b, ObjectDatabase::Access::ReadWrite);
        fillTaught(db, "cup", 1, 5);
        db.import(readJson(json));
        auto objects = db.taughtObjects();
        ASSERT_EQ(objects.size(), 2u);
        EXPECT_EQ(objects[1].name, "mug");
        ObjectDatabase src(a, ObjectDatabase::Access::ReadOnly);
        expectSameSnapshot(objects[1].snapshots[1], src.taughtObjects()[0].snapshots[1]);
        ASSERT_TRUE(db.armFeatures());
        EXPECT_EQ(db.armFeatures()->descriptors.rows, 2);
        EXPECT_EQ(db.experiments().size(), 1u);
        EXPECT_TRUE(db.check().empty());
    }
    // A malformed export is refused before anything is written.
    std::ofstream(json) << R"({"heft_database": 1, "descriptor": {"type": "sift", "length": 64}})";
    std::string e = errorOf([&] { readJson(json); });
    EXPECT_NE(e.find("length"), std::string::npos) << e;
}

TEST(ObjectDatabase, RenameAndDelete) {
    auto p = scratchDb("rename");
    ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite);
    fillTaught(db, "a", 1, 3);
    fillTaught(db, "b", 1, 3);
    EXPECT_THROW(db.renameObject("a", "b"), Error);
    db.renameObject("a", "c");
    EXPECT_TRUE(db.taught("c"));
    db.deleteObject("b");
    EXPECT_EQ(db.info().snapshots, 1);
    EXPECT_EQ(db.info().sessions, 1);
    EXPECT_TRUE(db.check().empty());
}

// A snapshot's image is stored with it (in the same transaction) and read back, full or reduced.
// Resuming an object: its interrupted session joins the new one (its snapshots count), a complete
// one is kept, nothing is deleted.
TEST(ObjectDatabase, ResumedSessionsJoinTheInterruptedOnes) {
    auto p = scratchDb("resume");
    ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite);
    int64_t first = db.beginSession(SessionKind::ObjectTeaching, "mug", "test", "{}");
    db.addSnapshot(first, makeSnapshot(0, 4, 1));  // stopped here
    ASSERT_FALSE(db.taught("mug"));
    int64_t second = db.beginSession(SessionKind::ObjectTeaching, "mug", "test", "{}");
    for (int k = 0; k < 2; ++k) db.addSnapshot(second, makeSnapshot(k, 5, unsigned(k + 3)));
    db.endSession(second, 20, 15, ObjectDatabase::OtherSessions::Join);
    EXPECT_TRUE(db.taught("mug"));
    EXPECT_EQ(db.info().sessions, 2);
    EXPECT_EQ(db.info().incompleteSessions, 0);
    ASSERT_EQ(db.taughtObjects().size(), 1u);
    EXPECT_EQ(db.taughtObjects()[0].snapshots.size(), 3u);
    // Resuming a taught object adds to it; Keep leaves the others as they are.
    int64_t third = db.beginSession(SessionKind::ObjectTeaching, "mug", "test", "{}");
    db.addSnapshot(third, makeSnapshot(0, 5, 9));
    db.endSession(third, 5, 15, ObjectDatabase::OtherSessions::Join);
    EXPECT_EQ(db.taughtObjects()[0].snapshots.size(), 4u);
    EXPECT_TRUE(db.check().empty());
}

// The thumbnail: the snapshot with an image and the most object features, with their box; an
// object with only an interrupted session has one too.
TEST(ObjectDatabase, ThumbnailIsTheSnapshotWithTheMostObjectFeatures) {
    auto p = scratchDb("thumbnails");
    ObjectDatabase db(p, ObjectDatabase::Access::ReadWrite);
    int64_t s = db.beginSession(SessionKind::ObjectTeaching, "cup", "test", "{}");
    db.addSnapshot(s, makeSnapshot(0, 6, 1));              // object features at i = 1, 4
    int64_t most = db.addSnapshot(s, makeSnapshot(1, 9, 2));  // i = 1, 4, 7: x 11..17, y 21..27
    db.endSession(s, 10, 15, ObjectDatabase::OtherSessions::Replace);
    int64_t stopped = db.beginSession(SessionKind::ObjectTeaching, "plate", "test", "{}");
    int64_t only = db.addSnapshot(stopped, makeSnapshot(0, 3, 4));
    auto thumbs = db.thumbnails();
    ASSERT_EQ(thumbs.size(), 2u);
    EXPECT_EQ(thumbs.at("cup").snapshotId, most);
    EXPECT_FLOAT_EQ(thumbs.at("cup").objectBox_px.x, 11.f);
    EXPECT_FLOAT_EQ(thumbs.at("cup").objectBox_px.y, 21.f);
    EXPECT_FLOAT_EQ(thumbs.at("cup").objectBox_px.width, 6.f);
    EXPECT_FLOAT_EQ(thumbs.at("cup").objectBox_px.height, 6.f);
    EXPECT_EQ(thumbs.at("plate").snapshotId, only);
}

TEST(ObjectDatabase, KeepsSnapshotImages) {
    fs::path p = scratchDb("images");
    ObjectDatabase db(p.string(), ObjectDatabase::Access::ReadWrite);
    int64_t s = db.beginSession(SessionKind::ObjectTeaching, "cup", "test", "{}");
    Snapshot a = makeSnapshot(0, 6, 3);
    Snapshot b = makeSnapshot(1, 6, 4);
    b.imageJpeg.clear();
    cv::Mat image(480, 640, CV_8UC3, cv::Scalar(40, 120, 200));
    cv::imencode(".jpg", image, a.imageJpeg);
    int64_t withImage = db.addSnapshot(s, a);
    int64_t without = db.addSnapshot(s, b);
    db.endSession(s, 10, 4.5, ObjectDatabase::OtherSessions::Replace);
    cv::Mat full = db.snapshotImage(withImage, cv::IMREAD_COLOR);
    ASSERT_EQ(full.size(), cv::Size(640, 480));
    EXPECT_LT(cv::norm(full, image, cv::NORM_INF), 8.0);  // JPEG, nearly exact on a flat image
    EXPECT_EQ(db.snapshotImage(withImage, cv::IMREAD_REDUCED_COLOR_4).size(), cv::Size(160, 120));
    EXPECT_TRUE(db.snapshotImage(without, cv::IMREAD_COLOR).empty());
    auto cup = db.taughtObject("cup");
    ASSERT_TRUE(cup);
    EXPECT_EQ(cup->snapshots[0].imageJpeg, a.imageJpeg);
    EXPECT_TRUE(cup->snapshots[1].imageJpeg.empty());
    EXPECT_FALSE(db.taughtObject("plate"));
}

// The operator's review: labels set by hand win over the stages (and over refinement's relabelling),
// a dropped snapshot goes with its features and image, the rest are renumbered, check() passes;
// an edit naming a missing snapshot changes nothing.
TEST(ObjectDatabase, AppliesTheOperatorsReviewInOneTransaction) {
    fs::path p = scratchDb("review");
    ObjectDatabase db(p.string(), ObjectDatabase::Access::ReadWrite);
    fillTaught(db, "cup", 4, 9);
    auto cup = *db.taughtObject("cup");
    int64_t keep = cup.snapshots[1].id, drop = cup.snapshots[2].id;
    ASSERT_EQ(cup.snapshots[1].features[1].label, FeatureLabel::Object);
    ASSERT_EQ(cup.snapshots[1].features[0].label, FeatureLabel::Arm);
    int64_t before = db.revision();
    db.applyReview({{keep, {{1, FeatureLabel::Background}, {0, FeatureLabel::Object}}, false}, {drop, {}, true}});
    EXPECT_GT(db.revision(), before);
    auto after = *db.taughtObject("cup");
    ASSERT_EQ(after.snapshots.size(), 3u);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(after.snapshots[size_t(k)].number, k);
    EXPECT_EQ(after.snapshots[2].id, cup.snapshots[3].id);
    const auto& f0 = after.snapshots[1].features[0];
    const auto& f1 = after.snapshots[1].features[1];
    EXPECT_EQ(f1.label, FeatureLabel::Background);
    EXPECT_EQ(f0.label, FeatureLabel::Object);
    EXPECT_TRUE(f0.operatorSet && f1.operatorSet);
    EXPECT_FALSE(after.snapshots[1].features[2].operatorSet);
    EXPECT_EQ(f0.armMatch, cup.snapshots[1].features[0].armMatch);  // the stage's verdict is kept
    EXPECT_EQ(labelWith(f0, true), FeatureLabel::Object);            // but the operator's label wins
    EXPECT_TRUE(db.check().empty());

    std::string bytes = slurp(p);
    EXPECT_THROW(db.applyReview({{keep, {{2, FeatureLabel::Arm}}, false}, {999999, {}, true}}), Error);
    auto unchanged = *db.taughtObject("cup");
    EXPECT_EQ(unchanged.snapshots[1].features[2].label, after.snapshots[1].features[2].label);
    EXPECT_FALSE(unchanged.snapshots[1].features[2].operatorSet);
}

TEST(ObjectDatabase, ConcurrentReplacementAndInvalidSnapshotsAreClearErrors) {
    auto dir = test::scratchDir("db-concurrent");
    ObjectDatabase db((dir / "o.heftdb").string(), ObjectDatabase::Access::ReadWrite);
    // Two teachings of one object: the first to finish (replacing the others) removes the second.
    int64_t first = db.beginSession(SessionKind::ObjectTeaching, "mug", "a", "{}");
    int64_t second = db.beginSession(SessionKind::ObjectTeaching, "mug", "b", "{}");
    db.addSnapshot(first, makeSnapshot(0, 4, 1));
    db.endSession(first, 10, 15, ObjectDatabase::OtherSessions::Replace);
    try {
        db.addSnapshot(second, makeSnapshot(0, 4, 2));
        FAIL() << "a snapshot of a replaced session was stored";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("another teaching of the same object"), std::string::npos) << e.what();
    }
    int64_t third = db.beginSession(SessionKind::ObjectTeaching, "cup", "c", "{}");
    Snapshot nan = makeSnapshot(0, 4, 3);
    nan.time_s = std::nan("");
    try {
        db.addSnapshot(third, nan);
        FAIL() << "a NaN time was stored";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("time"), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find("NOT NULL"), std::string::npos) << e.what();
    }
}
