// The object database on PostgreSQL (issue 42), against a private cluster this process starts:
// the same writes give the same database as on SQLite (export JSON identical, check clean),
// several writers at once lose nothing, and a wrong URI, a server that is down, a wrong password,
// a newer schema or a foreign database are refused by name with nothing written.
#include "core/db/db_json.h"
#include "core/db/object_database.h"
#include "core/db/postgres_connection.h"
#include "core/db/schema.h"
#include "core/db/sql_connection.h"
#include "core/error.h"
#include "db_fixtures.h"
#include "../support/json_without.h"
#include "../support/private_postgres.h"
#include "test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <thread>

using namespace heft;
using namespace heft::db;
using heft::test::fillTaught;
using heft::test::makeSnapshot;
using heft::test::errorOf;
namespace fs = std::filesystem;

namespace {

// An arm training, two taught objects (one resumed), a labelled test image and an experiment.
void fillEverything(ObjectDatabase& db) {
    int64_t arm = db.beginSession(SessionKind::ArmTraining, "", "rig", R"({"a": 1})");
    db.addSnapshot(arm, makeSnapshot(0, 6, 9, true));
    db.endSession(arm, 5, 4.5, ObjectDatabase::OtherSessions::Keep);
    fillTaught(db, "mug", 3, 7);
    fillTaught(db, "box", 2, 5);
    int64_t more = db.beginSession(SessionKind::ObjectTeaching, "box", "test", "{}");
    db.addSnapshot(more, makeSnapshot(0, 4, 31));
    db.endSession(more, 3, 4.5, ObjectDatabase::OtherSessions::Join);
    TestImage t;
    t.name = "scene 1";
    t.left = cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 20, 30));
    t.labels = cv::Mat::zeros(48, 64, CV_8U);
    t.labels(cv::Rect(5, 5, 10, 10)) = 2;
    t.classes[2] = {"object", "mug"};
    db.addTestImage(t);
    db.addExperiment("fig8", R"({"scenes": 2})", R"({"precision": 0.5})");
}

std::string exported(ObjectDatabase& db, const fs::path& file) {
    writeJson(db.contents(), file.string());
    return test::fileBytes(file);
}

// The export without the clock's times, which differ between two databases written one after the other.
nlohmann::json withoutTimes(const nlohmann::json& j) { return test::withoutKeys(j, {"created", "started", "ended", "updated"}); }

}  // namespace

TEST(PostgresStore, TheSameWritesGiveTheSameDatabaseAsSqlite) {
    HEFT_PRIVATE_POSTGRES(pg);
    const fs::path dir = test::scratchDir("pg-same");
    const std::string uri = pg.createDatabase("same");
    ObjectDatabase server(uri, ObjectDatabase::Access::ReadWrite);
    ObjectDatabase file((dir / "same.db").string(), ObjectDatabase::Access::ReadWrite);
    fillEverything(server);
    fillEverything(file);
    EXPECT_EQ(server.schemaVersion(), currentSchemaVersion());
    EXPECT_TRUE(server.check().empty()) << server.check().front();
    EXPECT_EQ(server.revision(), file.revision());
    // Everything the export holds, but the clock's times.
    const auto a = nlohmann::json::parse(exported(server, dir / "server.json"));
    const auto b = nlohmann::json::parse(exported(file, dir / "file.json"));
    EXPECT_EQ(withoutTimes(a), withoutTimes(b));
    EXPECT_GT(a.dump().size(), 10000u);
    const auto fs = file.objectFeatures(), ss = server.objectFeatures();
    EXPECT_EQ(ss.objectNames, fs.objectNames);
    EXPECT_EQ(cv::norm(ss.descriptors, fs.descriptors, cv::NORM_INF), 0.0);
    EXPECT_EQ(ss.pointOf.size(), fs.pointOf.size());
    ASSERT_TRUE(server.armFeatures());
    EXPECT_EQ(server.armFeatures()->descriptors.rows, file.armFeatures()->descriptors.rows);
    const DatabaseInfo si = server.info(), fi = file.info();
    EXPECT_EQ(si.objects, fi.objects);
    EXPECT_EQ(si.snapshots, fi.snapshots);
    EXPECT_EQ(si.objectFeatures, fi.objectFeatures);
    EXPECT_EQ(si.labelledImages, 1);
    EXPECT_GT(si.fileBytes, 0);
    // Reopened read-only, as recognition opens it.
    ObjectDatabase reader(uri, ObjectDatabase::Access::ReadOnly);
    EXPECT_EQ(reader.taughtObjects().size(), 2u);
    EXPECT_THROW(reader.addExperiment("x", "{}", "{}"), Error);
}

TEST(PostgresStore, AnImportIntoTheServerEqualsTheFileItCameFrom) {
    HEFT_PRIVATE_POSTGRES(pg);
    const fs::path dir = test::scratchDir("pg-import");
    ObjectDatabase file((dir / "a.db").string(), ObjectDatabase::Access::ReadWrite);
    fillEverything(file);
    const std::string first = exported(file, dir / "a.json");
    ObjectDatabase server(pg.createDatabase("imported"), ObjectDatabase::Access::ReadWrite);
    server.import(file.contents());
    ObjectDatabase back((dir / "b.db").string(), ObjectDatabase::Access::ReadWrite);
    back.import(server.contents());
    EXPECT_EQ(exported(back, dir / "b.json"), first);
    EXPECT_TRUE(server.check().empty());
}

TEST(PostgresStore, FourWritersAtOnceLoseNothing) {
    HEFT_PRIVATE_POSTGRES(pg);
    const std::string uri = pg.createDatabase("writers");
    { ObjectDatabase create(uri, ObjectDatabase::Access::ReadWrite); }
    std::atomic<int> failures{0};
    std::vector<std::thread> writers;
    for (int w = 0; w < 4; ++w)
        writers.emplace_back([&, w] {
            try {
                ObjectDatabase db(uri, ObjectDatabase::Access::ReadWrite, 30000);  // a loaded machine's writers wait
                int64_t s = db.beginSession(SessionKind::ObjectTeaching, "object" + std::to_string(w), "test", "{}");
                for (int k = 0; k < 6; ++k) db.addSnapshot(s, makeSnapshot(k, 5 + w, unsigned(10 * w + k)));
                db.endSession(s, 30, 4.5, ObjectDatabase::OtherSessions::Replace);
            } catch (const Error& e) {
                ADD_FAILURE() << "writer " << w << ": " << e.what();
                ++failures;
            }
        });
    for (auto& t : writers) t.join();
    ASSERT_EQ(failures, 0);
    ObjectDatabase db(uri, ObjectDatabase::Access::ReadOnly);
    const auto info = db.info();
    ASSERT_EQ(info.perObject.size(), 4u);
    for (const auto& o : info.perObject) {
        EXPECT_EQ(o.snapshots, 6) << o.name;
        EXPECT_EQ(o.sessions, 1) << o.name;
    }
    EXPECT_EQ(info.incompleteSessions, 0);
    // Each commit bumps the revision once (begin, six snapshots, end): none lost to another writer.
    EXPECT_EQ(db.revision(), 4 * (1 + 6 + 1)) << "a revision bump was lost";
    EXPECT_TRUE(db.check().empty());
}

// Two robots teaching one object name at once (docs/cli.md): the first to end is the object, the
// other is told at its next write, as on SQLite.
TEST(PostgresStore, TwoTeachingsOfOneNameTheFirstToEndIsTheObject) {
    HEFT_PRIVATE_POSTGRES(pg);
    const std::string uri = pg.createDatabase("clash");
    ObjectDatabase a(uri, ObjectDatabase::Access::ReadWrite), b(uri, ObjectDatabase::Access::ReadWrite);
    int64_t first = a.beginSession(SessionKind::ObjectTeaching, "mug", "robot a", "{}");
    int64_t second = b.beginSession(SessionKind::ObjectTeaching, "mug", "robot b", "{}");
    a.addSnapshot(first, makeSnapshot(0, 4, 1));
    b.addSnapshot(second, makeSnapshot(0, 4, 2));
    a.endSession(first, 10, 15, ObjectDatabase::OtherSessions::Replace);
    std::string e = errorOf([&] { b.addSnapshot(second, makeSnapshot(1, 4, 3)); });
    EXPECT_NE(e.find("another teaching of the same object finished first"), std::string::npos) << e;
    EXPECT_THROW(b.endSession(second, 10, 15, ObjectDatabase::OtherSessions::Replace), Error);
    const auto info = a.info();
    ASSERT_EQ(info.perObject.size(), 1u);
    EXPECT_EQ(info.perObject[0].sessions, 1);
    EXPECT_EQ(info.perObject[0].snapshots, 1);
    EXPECT_EQ(a.sessions(false).back().source, "robot a");
    EXPECT_TRUE(a.check().empty());
}

TEST(PostgresStore, BadConnectionsAreRefusedByNameWithoutThePassword) {
    HEFT_PRIVATE_POSTGRES(pg);
    const std::string uri = pg.createDatabase("bad");
    // A server that is not there (no socket in that folder).
    std::string e = errorOf([] { ObjectDatabase("postgresql://heft@/x?host=/nonexistent-heft", ObjectDatabase::Access::ReadWrite); });
    EXPECT_NE(e.find("postgresql://heft@/x?host=/nonexistent-heft"), std::string::npos) << e;
    EXPECT_NE(e.find("cannot connect"), std::string::npos) << e;
    // A wrong password (from PGPASSWORD, as libpq reads it): refused, and no message repeats it.
    const std::string guarded = "postgresql://secret@/bad?host=" + pg.socketDir().string();
    ::setenv("PGPASSWORD", "not-the-password", 1);
    e = errorOf([&] { ObjectDatabase(guarded, ObjectDatabase::Access::ReadWrite); });
    EXPECT_NE(e.find("password authentication failed"), std::string::npos) << e;
    EXPECT_EQ(e.find("not-the-password"), std::string::npos) << e;
    ::setenv("PGPASSWORD", "right-password", 1);
    EXPECT_NO_THROW(ObjectDatabase(guarded, ObjectDatabase::Access::ReadWrite));
    ::unsetenv("PGPASSWORD");
    // A password in the URI itself is refused before any connection, without repeating it.
    const std::string inUri = "postgresql://secret:right-password@/bad?host=" + pg.socketDir().string();
    e = errorOf([&] { ObjectDatabase(inUri, ObjectDatabase::Access::ReadWrite); });
    EXPECT_NE(e.find("PGPASSWORD"), std::string::npos) << e;
    EXPECT_EQ(e.find("right-password"), std::string::npos) << e;
    EXPECT_EQ(displayName(inUri), guarded);
    EXPECT_EQ(displayName("postgres://u@h/db?password=p1&sslmode=disable"), "postgres://u@h/db?sslmode=disable");
    // A database that does not exist on a server that does.
    e = errorOf([&] { ObjectDatabase(pg.uri("nosuchdb"), ObjectDatabase::Access::ReadWrite); });
    EXPECT_NE(e.find("nosuchdb"), std::string::npos) << e;
    // Read-only on an empty database: nothing is created.
    const std::string empty = pg.createDatabase("emptyone");
    e = errorOf([&] { ObjectDatabase(empty, ObjectDatabase::Access::ReadOnly); });
    EXPECT_NE(e.find("empty, not a Heft database"), std::string::npos) << e;
}

TEST(PostgresStore, ANewerSchemaOrAForeignDatabaseIsLeftUntouched) {
    HEFT_PRIVATE_POSTGRES(pg);
    const std::string uri = pg.createDatabase("newer");
    { ObjectDatabase db(uri, ObjectDatabase::Access::ReadWrite); }
    std::string error;
    ASSERT_TRUE(pg.psql("newer", "UPDATE heft_schema SET version = 99", error)) << error;
    std::string e = errorOf([&] { ObjectDatabase(uri, ObjectDatabase::Access::ReadWrite); });
    EXPECT_NE(e.find("newer Heft (schema version 99"), std::string::npos) << e;
    const std::string foreign = pg.createDatabase("another_app");
    ASSERT_TRUE(pg.psql("another_app", "CREATE TABLE customers(id int)", error)) << error;
    e = errorOf([&] { ObjectDatabase(foreign, ObjectDatabase::Access::ReadWrite); });
    EXPECT_NE(e.find("not a Heft database"), std::string::npos) << e;
    ASSERT_TRUE(pg.psql("another_app", "SELECT 1/(CASE WHEN to_regclass('meta') IS NULL THEN 1 ELSE 0 END)", error))
        << "a table was created in the foreign database: " << error;
}

// A server database written by an earlier Heft (schema version 3) is brought up to date on its
// first write, in one transaction, keeping what it holds.
TEST(PostgresStore, AnOlderSchemaIsMigratedForward) {
    HEFT_PRIVATE_POSTGRES(pg);
    const std::string uri = pg.createDatabase("older");
    {
        auto c = openConnection(uri, {});
        c->beginWrite();
        for (size_t k = 0; k < 3; ++k) c->exec(migrationSql(k, Dialect::PostgreSQL));
        c->writeStamp(3);
        c->exec("INSERT INTO meta(key, value) VALUES('revision', '0')");
        c->exec("INSERT INTO objects(name, notes, created) VALUES('old mug', '', '2026-01-01T00:00:00Z')");
        c->commit();
    }
    std::string e = errorOf([&] { ObjectDatabase(uri, ObjectDatabase::Access::ReadOnly); });
    EXPECT_NE(e.find("heft db migrate"), std::string::npos) << e;
    ObjectDatabase db(uri, ObjectDatabase::Access::ReadWrite);
    EXPECT_EQ(db.schemaVersion(), currentSchemaVersion());
    ASSERT_EQ(db.objects().size(), 1u);
    EXPECT_EQ(db.objects()[0].name, "old mug");
    fillTaught(db, "new cup", 2, 5);  // the tables of versions 4 and 5 are there
    EXPECT_TRUE(db.check().empty());
}

TEST(PostgresStore, SchemaTranslationKeepsForeignKeysAndIdentities) {
    const std::string s = postgresSchemaSql("id INTEGER PRIMARY KEY,\n snapshot_id INTEGER PRIMARY KEY REFERENCES "
                                            "snapshots(id), x REAL, jpeg BLOB NOT NULL");
    EXPECT_EQ(s, "id BIGINT GENERATED BY DEFAULT AS IDENTITY PRIMARY KEY,\n snapshot_id BIGINT PRIMARY KEY REFERENCES "
                 "snapshots(id), x DOUBLE PRECISION, jpeg BYTEA NOT NULL");
    int n = 0;
    EXPECT_EQ(postgresParameters("SELECT '?' FROM t WHERE a = ? AND b IN (?, ?)", &n),
              "SELECT '?' FROM t WHERE a = $1 AND b IN ($2, $3)");
    EXPECT_EQ(n, 3);
    EXPECT_TRUE(isServerUri("postgresql:///heft?host=/tmp/s"));
    EXPECT_TRUE(isServerUri("postgres://h/db"));
    EXPECT_FALSE(isServerUri("objects.db"));
    EXPECT_FALSE(isServerUri("postgresql.db"));
}
