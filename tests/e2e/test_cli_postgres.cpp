// A lab's shared store (issue 42) end to end: heft processes teaching into one PostgreSQL
// database at once (a private cluster this test starts on a Unix socket of its own), a teacher
// killed mid-session, `heft db copy` both ways, recognition identical on both kinds of store, and
// bad connections refused by name with exit 2.
#include "../support/json_without.h"
#include "../support/private_postgres.h"
#include "cli_runner.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <thread>

using namespace heft::test;
using heft::test::withoutKeys;
namespace fs = std::filesystem;

namespace {

nlohmann::json infoOf(const std::string& db) {
    auto out = scratch("pg-info") / "info.json";
    auto r = runHeft({"db", "info", db, "--json", out.string()});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return r.exitCode == 0 ? readJson(out) : nlohmann::json::object();
}

// Per object: sessions, snapshots and object features, by name (ids differ between stores).
std::map<std::string, nlohmann::json> perObject(const nlohmann::json& info) {
    std::map<std::string, nlohmann::json> out;
    for (const auto& o : info.value("per_object", nlohmann::json::array())) out[o["name"]] = o;
    return out;
}

std::vector<std::string> teach(const std::string& db, int k, int snapshots = 4) {
    // The writers wait for each other's lock up to 30 s: four at once on two loaded cores.
    return {"teach",       "--source", "sim", "--object", "object" + std::to_string(k), "--db", db,
            "--snapshots", std::to_string(snapshots), "--set", "sim.object_index=" + std::to_string(k),
            "--busy-timeout-ms", "30000"};
}

void expectCheckOk(const std::string& db) {
    auto r = runHeft({"db", "check", db});
    EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
}

// A result without what differs between two stores and two runs: timings, paths, creation times.
nlohmann::json withoutTimings(const nlohmann::json& j) {
    return withoutKeys(j, {"timings_ms", "index_source", "index_library", "feature_store", "database", "db", "created", "path", "recognition_ms_per_image"});
}

}  // namespace

TEST(CliPostgres, FourTeachersAtOnceStoreWhatFourSequentialRunsStoreInSqlite) {
    HEFT_PRIVATE_POSTGRES(pg);
    const std::string server = pg.createDatabase("lab");
    const std::string file = (scratch("pg-four") / "sequential.heftdb").string();
    for (const std::string& db : {server, file}) {
        auto r = runHeft({"train-arm", "--source", "sim", "--db", db, "--snapshots", "4"});
        ASSERT_EQ(r.exitCode, 0) << r.err;
    }
    std::vector<heft::test::CliResult> results(4);
    std::vector<std::thread> teachers;
    for (int k = 0; k < 4; ++k) teachers.emplace_back([&, k] { results[size_t(k)] = runHeft(teach(server, k)); });
    for (auto& t : teachers) t.join();
    for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(results[size_t(k)].exitCode, 0) << "teacher " << k << ": " << results[size_t(k)].err;
        auto r = runHeft(teach(file, k));
        ASSERT_EQ(r.exitCode, 0) << r.err;
    }
    expectCheckOk(server);
    const auto s = infoOf(server), f = infoOf(file);
    EXPECT_EQ(s["objects"], 4);
    EXPECT_EQ(s["incomplete_sessions"], 0);
    EXPECT_EQ(perObject(s), perObject(f));
    EXPECT_EQ(s["features"], f["features"]);
    EXPECT_EQ(s["arm_features"], f["arm_features"]);
    EXPECT_EQ(s["path"].get<std::string>().rfind("postgresql://", 0), 0u);
}

// The 20-kill test's rules on the server, with three other teachers writing meanwhile: after each
// kill `db check` passes, the others completed, and what was committed before is still there.
TEST(CliPostgres, AKilledTeacherLosesOnlyItsOwnSessionAndTheOthersComplete) {
    HEFT_PRIVATE_POSTGRES(pg);
    const std::string server = pg.createDatabase("kills");
    auto arm = runHeft({"train-arm", "--source", "sim", "--db", server, "--snapshots", "4"});
    ASSERT_EQ(arm.exitCode, 0) << arm.err;
    std::mt19937 rng(42u);
    std::uniform_int_distribution<int> framesBeforeKill(1, 25);
    std::map<std::string, int64_t> committed;
    for (int round = 0; round < 3; ++round) {
        std::vector<heft::test::CliResult> results(4);
        std::vector<std::thread> teachers;
        const int killed = 4 * round;  // object names 0..11: each round teaches four new ones
        const int after = framesBeforeKill(rng);
        teachers.emplace_back([&] { results[0] = runHeftKilledAfter(teach(server, killed, 6), ": frame ", after, "KILL"); });
        for (int k = 1; k < 4; ++k)
            teachers.emplace_back([&, k] { results[size_t(k)] = runHeft(teach(server, killed + k, 3)); });
        for (auto& t : teachers) t.join();
        for (int k = 1; k < 4; ++k) EXPECT_EQ(results[size_t(k)].exitCode, 0) << results[size_t(k)].err;
        expectCheckOk(server);
        const auto objects = perObject(infoOf(server));
        for (const auto& [name, snapshots] : committed)
            EXPECT_EQ(objects.at(name)["snapshots"], snapshots) << name << " lost snapshots in round " << round;
        for (int k = 1; k < 4; ++k) {
            const std::string name = "object" + std::to_string(killed + k);
            ASSERT_TRUE(objects.count(name)) << name << " is missing";
            EXPECT_EQ(objects.at(name)["snapshots"], 3) << name;
        }
        for (const auto& [name, o] : objects) committed[name] = o["snapshots"].get<int64_t>();
    }
    // A killed session is kept incomplete (or was never begun): not taught, so not recognised.
    const auto info = infoOf(server);
    EXPECT_LE(info["incomplete_sessions"].get<int>(), 3);
    EXPECT_GE(info["objects"].get<int>(), 9);
}

TEST(CliPostgres, CopyToTheServerAndBackIsTheSameDatabaseAndRecognisesTheSame) {
    HEFT_SKIP_WITHOUT("recognition/museum/truth.json");
    HEFT_PRIVATE_POSTGRES(pg);
    const fs::path dir = scratch("pg-copy");
    const std::string museum = (dir / "museum.heftdb").string();
    for (const char* m : {"bbdd_00048", "bbdd_00251", "bbdd_00032", "bbdd_00252"}) {
        auto r = runHeft({"learn-image", "--db", museum, "--name", m, "--image",
                          (shared("recognition/museum/models") / (std::string(m) + ".jpg")).string()});
        ASSERT_EQ(r.exitCode, 0) << r.err;
    }
    const std::string server = pg.createDatabase("copied"), back = (dir / "back.heftdb").string();
    auto up = runHeft({"db", "copy", museum, server});
    ASSERT_EQ(up.exitCode, 0) << up.err;
    EXPECT_NE(up.out.find("4 objects"), std::string::npos) << up.out;
    auto down = runHeft({"db", "copy", server, back});
    ASSERT_EQ(down.exitCode, 0) << down.err;
    auto exportOf = [&](const std::string& db, const std::string& name) {
        auto out = dir / name;
        auto r = runHeft({"db", "export", db, "--json", out.string()});
        EXPECT_EQ(r.exitCode, 0) << r.err;
        return readText(out);
    };
    EXPECT_EQ(exportOf(back, "back.json"), exportOf(museum, "museum.json"));
    // A target that holds something is refused, and left as it was.
    auto again = runHeft({"db", "copy", museum, server});
    EXPECT_EQ(again.exitCode, 2);
    EXPECT_NE(again.err.find("is not empty"), std::string::npos) << again.err;
    EXPECT_EQ(infoOf(server)["objects"], 4);
    auto onFile = runHeft({"db", "copy", server, back});
    EXPECT_EQ(onFile.exitCode, 2);
    EXPECT_NE(onFile.err.find("exists and is not empty"), std::string::npos) << onFile.err;

    // The same photos recognised from the file and from the server: the same detections.
    fs::create_directories(dir / "photos");
    for (const char* q : {"00000", "00002", "00018"})
        fs::copy_file(shared("recognition/museum/queries") / (std::string(q) + ".jpg"), dir / "photos" / (std::string(q) + ".jpg"));
    auto recognise = [&](const std::string& db, const std::string& name) {
        auto out = dir / name;
        auto r = runHeft({"recognize", "--db", db, "--images", (dir / "photos").string(), "--json", out.string()});
        EXPECT_EQ(r.exitCode, 0) << r.err;
        return readJson(out);
    };
    const auto fromFile = recognise(museum, "file.json"), fromServer = recognise(server, "server.json");
    EXPECT_EQ(withoutTimings(fromServer), withoutTimings(fromFile));
    EXPECT_NE(fromFile.dump().find("bbdd_00"), std::string::npos) << "no painting was recognised";
    // The second run on the server loads the index it cached.
    const auto cached = recognise(server, "server2.json");
    EXPECT_EQ(withoutTimings(cached), withoutTimings(fromFile));
    EXPECT_EQ(cached["feature_store"], "loaded") << "the server's features are mapped from the cache, not read again";
    // What a robot taught offline, pushed to the server with merge (a second merge adds nothing).
    auto learned = runHeft({"learn-image", "--db", back, "--name", "bbdd_00182", "--image",
                            (shared("recognition/museum/models") / "bbdd_00182.jpg").string()});
    ASSERT_EQ(learned.exitCode, 0) << learned.err;
    for (int k = 0; k < 2; ++k) {
        auto merged = runHeft({"db", "merge", server, back});
        ASSERT_EQ(merged.exitCode, 0) << merged.err;
        EXPECT_NE(merged.out.find("5 objects now"), std::string::npos) << merged.out;
    }
    EXPECT_EQ(infoOf(server)["objects"], 5);
    expectCheckOk(server);
}

// A small Figure 8: its automatic database scored from the file and from a server copy, side by side.
TEST(CliPostgres, AFigure8DatabaseScoresTheSameOnTheServer) {
    HEFT_PRIVATE_POSTGRES(pg);
    const fs::path dir = scratch("pg-fig8");
    auto f = runHeft({"experiment", "fig8", "--objects", "2", "--snapshots", "3", "--scenes", "2", "--out", dir.string(),
                      "--json", (dir / "fig8.json").string()});
    ASSERT_EQ(f.exitCode, 0) << f.err;
    const std::string server = pg.createDatabase("fig8");
    ASSERT_EQ(runHeft({"db", "copy", (dir / "auto.heftdb").string(), server}).exitCode, 0);
    auto c = runHeft({"compare", "--db", (dir / "auto.heftdb").string(), "--db", server, "--testset",
                      (dir / "testset.heftdb").string(), "--json", (dir / "compare.json").string()});
    ASSERT_EQ(c.exitCode, 0) << c.err;
    const auto j = readJson(dir / "compare.json");
    ASSERT_TRUE(j.contains("databases")) << j.dump(1).substr(0, 2000);
    ASSERT_EQ(j["databases"].size(), 2u);
    EXPECT_EQ(withoutTimings(j["databases"][0]), withoutTimings(j["databases"][1]));
    EXPECT_EQ(j["databases"][1]["path"], server);
}

TEST(CliPostgres, BadConnectionsAreClearErrorsAndWriteNothing) {
    HEFT_PRIVATE_POSTGRES(pg);
    auto down = runHeft({"db", "info", "postgresql://heft@/lab?host=/nonexistent-heft-socket"});
    EXPECT_EQ(down.exitCode, 2);
    EXPECT_NE(down.err.find("cannot connect to the PostgreSQL server"), std::string::npos) << down.err;
    EXPECT_NE(down.err.find("/nonexistent-heft-socket"), std::string::npos) << down.err;
    auto malformed = runHeft({"db", "info", "postgresql://heft@/lab?host=" + pg.socketDir().string() + "&port=notaport"});
    EXPECT_EQ(malformed.exitCode, 2);
    EXPECT_NE(malformed.err.find("notaport"), std::string::npos) << malformed.err;
    auto noDb = runHeft({"train-arm", "--source", "sim", "--db", pg.uri("nosuch"), "--snapshots", "2"});
    EXPECT_EQ(noDb.exitCode, 2);
    EXPECT_NE(noDb.err.find("nosuch"), std::string::npos) << noDb.err;
    const std::string db = pg.createDatabase("guarded");
    const std::string guarded = "postgresql://secret@/guarded?host=" + pg.socketDir().string();
    ::setenv("PGPASSWORD", "wrong-one", 1);  // the child inherits it, as a user's shell passes it
    auto wrong = runHeft({"db", "migrate", guarded});
    ::unsetenv("PGPASSWORD");
    EXPECT_EQ(wrong.exitCode, 2);
    EXPECT_NE(wrong.err.find("password authentication failed"), std::string::npos) << wrong.err;
    EXPECT_EQ(wrong.err.find("wrong-one"), std::string::npos) << "the password was repeated: " << wrong.err;
    auto onTheLine = runHeft({"db", "info", "postgresql://secret:wrong-one@/guarded?host=" + pg.socketDir().string()});
    EXPECT_EQ(onTheLine.exitCode, 2);
    EXPECT_NE(onTheLine.err.find("~/.pgpass or PGPASSWORD"), std::string::npos) << onTheLine.err;
    EXPECT_EQ(onTheLine.err.find("wrong-one"), std::string::npos) << onTheLine.err;
    std::string error;
    ASSERT_TRUE(pg.psql("guarded", "SELECT 1/(CASE WHEN to_regclass('meta') IS NULL THEN 1 ELSE 0 END)", error))
        << "a refused connection wrote the schema: " << error;
    ASSERT_EQ(runHeft({"db", "migrate", db}).exitCode, 0);
    ASSERT_TRUE(pg.psql("guarded", "UPDATE heft_schema SET version = 42", error)) << error;
    auto newer = runHeft({"teach", "--source", "sim", "--object", "x", "--db", db, "--snapshots", "2"});
    EXPECT_EQ(newer.exitCode, 2);
    EXPECT_NE(newer.err.find("newer Heft (schema version 42"), std::string::npos) << newer.err;
}
