// heft db info|check|export|import|merge|copy|migrate|rename|delete: inspect and maintain object databases.
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "app/json_file.h"
#include "core/db/db_json.h"
#include "core/db/object_database.h"
#include "core/db/sql_connection.h"
#include "core/error.h"
#include "core/recog/feature_store.h"
#include "core/recog/hnsw_index.h"
#include "core/recog/index_file.h"

#include <cstdio>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace heft::app {

namespace {

using db::ObjectDatabase;

// The same file (by the file system), or the same server database (by its URI without password).
bool sameDatabase(const std::string& a, const std::string& b) {
    if (db::isServerUri(a) || db::isServerUri(b)) return db::displayName(a) == db::displayName(b);
    std::error_code ec;
    return std::filesystem::exists(b) && std::filesystem::equivalent(a, b, ec);
}

// Refuses a copy's target that holds anything: an existing non-empty file, or a database with
// Heft's rows (a new server database is given the schema, and nothing else, by the check).
void refuseFilledTarget(const std::string& dest) {
    if (!db::isServerUri(dest)) {
        std::error_code ec;
        if (std::filesystem::exists(dest, ec) && std::filesystem::file_size(dest, ec) > 0)
            throw Error(dest + " exists and is not empty; heft db copy writes only a new or empty database "
                               "(heft db merge adds to one)");
        return;
    }
    ObjectDatabase target(dest, ObjectDatabase::Access::ReadWrite);
    const db::DatabaseInfo i = target.info();
    if (i.objects + i.sessions + i.testImages + i.experiments + i.rgbdViews > 0)
        throw Error(target.path() + " is not empty (" + std::to_string(i.objects) + " objects, " +
                    std::to_string(i.sessions) + " sessions); heft db copy writes only a new or empty database "
                    "(heft db merge adds to one)");
}

// SOURCE -> DEST, either an SQLite file or a PostgreSQL URI each: the source's checked contents,
// read as one state, written in one transaction (a failure leaves no new file behind).
int copy(int argc, char** argv) {
    Args args = argsFor("db", argc, argv, 2, 2);
    if (args.positional().size() != 2) throw Error("heft db copy SOURCE DEST: name the source and the target");
    const std::string& from = args.positional()[0];
    const std::string& to = args.positional()[1];
    if (sameDatabase(from, to)) throw Error(db::displayName(to) + " is the source database itself");
    ObjectDatabase source(from, ObjectDatabase::Access::ReadOnly);
    if (std::vector<std::string> problems = source.check(); !problems.empty())
        throw Error(source.path() + ": " + std::to_string(problems.size()) + " broken rows (`heft db check " +
                    source.path() + "` lists them); nothing was copied: " + problems.front());
    const db::DatabaseContents contents = source.contents();
    refuseFilledTarget(to);
    const bool newFile = !db::isServerUri(to) && !std::filesystem::exists(to);
    try {
        ObjectDatabase target(to, ObjectDatabase::Access::ReadWrite);
        target.import(contents);
        const db::DatabaseInfo i = target.info();
        std::printf("copied %s -> %s: %lld objects, %lld sessions, %lld snapshots, %lld features, %lld test images, "
                    "%lld experiment results, %lld RGB-D views\n",
                    source.path().c_str(), target.path().c_str(), (long long)i.objects, (long long)i.sessions,
                    (long long)i.snapshots, (long long)i.features, (long long)i.testImages, (long long)i.experiments,
                    (long long)i.rgbdViews);
    } catch (...) {
        std::error_code ec;
        if (newFile) {
            for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(to + suffix, ec);
        }
        throw;
    }
    return 0;
}

std::string onlyPositional(const Args& args, const char* what) {
    if (args.positional().size() != 1) throw Error(std::string("heft db ") + what + " takes one database: DB");
    return args.positional()[0];
}

nlohmann::json infoJson(const db::DatabaseInfo& i, const std::string& path) {
    nlohmann::json objects = nlohmann::json::array();
    for (const auto& o : i.perObject)
        objects.push_back({{"name", o.name}, {"sessions", o.sessions}, {"snapshots", o.snapshots},
                           {"object_features", o.objectFeatures}});
    return {{"path", path}, {"schema_version", i.schemaVersion}, {"objects", i.objects}, {"sessions", i.sessions},
            {"incomplete_sessions", i.incompleteSessions}, {"snapshots", i.snapshots}, {"posed_snapshots", i.posedSnapshots}, {"features", i.features},
            {"object_features", i.objectFeatures}, {"arm_features", i.armFeatures}, {"arm_session", i.armSession},
            {"test_images", i.testImages}, {"labelled_images", i.labelledImages}, {"experiments", i.experiments},
            {"rgbd_views", i.rgbdViews}, {"file_bytes", i.fileBytes}, {"per_object", objects}};
}

int info(int argc, char** argv) {
    Args args = argsFor("db", argc, argv, 2, 1);
    std::string path = onlyPositional(args, "info");
    ObjectDatabase database(path, ObjectDatabase::Access::ReadOnly);
    path = database.path();  // a server's URI without its password
    db::DatabaseInfo i = database.info();
    if (args.has("json")) writeJson(infoJson(i, path), args.require("json"));
    std::printf("%s: Heft database, schema version %d, %.1f MiB\n", path.c_str(), i.schemaVersion,
                double(i.fileBytes) / (1024.0 * 1024.0));
    std::printf("  %lld objects, %lld sessions (%lld incomplete), %lld snapshots, %lld features (%lld object)\n",
                (long long)i.objects, (long long)i.sessions, (long long)i.incompleteSessions, (long long)i.snapshots,
                (long long)i.features, (long long)i.objectFeatures);
    std::printf("  %lld of the snapshots with the gripper pose (placed in their object's frame by it)\n",
                (long long)i.posedSnapshots);
    std::printf("  arm database: %s\n", i.armSession ? (std::to_string(i.armFeatures) + " arm features (session " +
                                                        std::to_string(i.armSession) + ")").c_str()
                                                      : "none (run heft train-arm)");
    std::printf("  %lld test images (%lld labelled), %lld experiment results, %lld RGB-D views\n", (long long)i.testImages,
                (long long)i.labelledImages, (long long)i.experiments, (long long)i.rgbdViews);
    for (const auto& o : i.perObject)
        std::printf("  object '%s': %lld sessions, %lld snapshots, %lld object features\n", o.name.c_str(),
                    (long long)o.sessions, (long long)o.snapshots, (long long)o.objectFeatures);
    return 0;
}

int check(int argc, char** argv) {
    Args args = argsFor("db", argc, argv, 2, 1);
    std::string path = onlyPositional(args, "check");
    ObjectDatabase database(path, ObjectDatabase::Access::ReadOnly);
    path = database.path();
    std::vector<std::string> problems = database.check();
    // The recognizer's files beside it, every byte (on open only their small parts are checked):
    // a damaged one is not the database's problem, but the operator is told to remove it.
    auto checkBeside = [](const std::string& file, const std::function<std::string(const std::string&)>& problemOf) {
        if (!std::filesystem::exists(file)) return nlohmann::json(nullptr);
        const std::string problem = problemOf(file);
        if (problem.empty()) std::printf("%s: ok\n", file.c_str());
        else std::fprintf(stderr, "%s: %s (remove it: the next recognition writes it anew)\n", file.c_str(), problem.c_str());
        return nlohmann::json{{"path", file}, {"ok", problem.empty()}, {"problem", problem}};
    };
    const nlohmann::json storeJson = checkBeside(featureStorePath(path), featureStoreProblem);
    const nlohmann::json graphJson = checkBeside(indexFileBeside(path, 0).beside(".hnsw"), HnswIndex::fileProblem);
    if (args.has("json"))
        writeJson({{"path", path}, {"ok", problems.empty()}, {"problems", problems}, {"feature_store", storeJson}, {"hnsw_index", graphJson}}, args.require("json"));
    if (problems.empty()) {
        db::DatabaseInfo i = database.info();
        std::printf("%s: ok (%lld snapshots, %lld features; %lld incomplete sessions)\n", path.c_str(),
                    (long long)i.snapshots, (long long)i.features, (long long)i.incompleteSessions);
        return 0;
    }
    std::fprintf(stderr, "%s: %zu problems\n", path.c_str(), problems.size());
    for (const auto& p : problems) std::fprintf(stderr, "  %s\n", p.c_str());
    return 1;
}

int exportDb(int argc, char** argv) {
    Args args = argsFor("db", argc, argv, 2, 1);
    std::string path = onlyPositional(args, "export");
    ObjectDatabase database(path, ObjectDatabase::Access::ReadOnly);
    path = database.path();
    db::writeJson(database.contents(), args.require("json"));
    std::printf("exported %s -> %s\n", path.c_str(), args.require("json").c_str());
    return 0;
}

int importDb(int argc, char** argv) {
    Args args = argsFor("db", argc, argv, 2, 1);
    std::string path = onlyPositional(args, "import");
    db::DatabaseContents c = db::readJson(args.require("json"));  // read and checked before the database is touched
    ObjectDatabase database(path, ObjectDatabase::Access::ReadWrite);
    path = database.path();
    try {
        database.import(c);
    } catch (const Error& e) {
        throw Error(args.require("json") + " into " + e.what());
    }
    std::printf("imported %zu objects, %zu sessions, %zu test images into %s\n", c.objects.size(), c.sessions.size(),
                c.testImages.size(), path.c_str());
    return 0;
}

// Sources are checked first (`db check`'s invariants) and read each as one consistent state; the
// target gets what they hold and it does not, in one transaction (ObjectDatabase::merge): merging
// the same source again changes nothing, and a session still being written is left for later.
int merge(int argc, char** argv) {
    Args args = argsFor("db", argc, argv, 2, SIZE_MAX);
    if (args.positional().size() < 2) throw Error("heft db merge DB SOURCE...: name the target and at least one source");
    std::string path = args.positional()[0];
    std::vector<db::MergeSource> sources;
    for (size_t k = 1; k < args.positional().size(); ++k) {
        if (sameDatabase(args.positional()[k], path)) throw Error(db::displayName(args.positional()[k]) + " is the target database itself");
        ObjectDatabase source(args.positional()[k], ObjectDatabase::Access::ReadOnly);
        const std::string& src = source.path();
        if (std::vector<std::string> problems = source.check(); !problems.empty()) {
            std::string list;
            for (size_t i = 0; i < problems.size() && i < 5; ++i) list += "\n  " + problems[i];
            throw Error(src + ": " + std::to_string(problems.size()) + " broken rows (`heft db check " + src +
                        "` lists them); nothing was merged into " + path + ":" + list);
        }
        sources.push_back({src, source.contents()});
    }
    ObjectDatabase database(path, ObjectDatabase::Access::ReadWrite);
    path = database.path();
    db::MergeReport r = database.merge(sources);
    for (const auto& note : r.notes) std::printf("%s\n", note.c_str());
    std::printf("merged %zu sources into %s: %lld sessions (%lld snapshots), %lld test images, "
                "%lld experiment results, %lld RGB-D views copied; %lld already there; %zu objects now\n",
                sources.size(), path.c_str(), (long long)r.sessions, (long long)r.snapshots, (long long)r.testImages,
                (long long)r.experiments, (long long)r.rgbdViews, (long long)r.alreadyHere, database.objects().size());
    return 0;
}

int migrate(int argc, char** argv) {
    Args args = argsFor("db", argc, argv, 2, 1);
    std::string path = onlyPositional(args, "migrate");
    if (!db::isServerUri(path) && !std::filesystem::exists(path)) throw Error(path + ": no such database");
    ObjectDatabase database(path, ObjectDatabase::Access::ReadWrite);
    std::printf("%s: schema version %d\n", database.path().c_str(), database.schemaVersion());
    return 0;
}

int rename(int argc, char** argv) {
    Args args = argsFor("db", argc, argv, 2, 1);
    ObjectDatabase database(onlyPositional(args, "rename"), ObjectDatabase::Access::ReadWrite);
    database.renameObject(args.require("object"), args.require("to"));
    return 0;
}

int remove(int argc, char** argv) {
    Args args = argsFor("db", argc, argv, 2, 1);
    ObjectDatabase database(onlyPositional(args, "delete"), ObjectDatabase::Access::ReadWrite);
    database.deleteObject(args.require("object"));
    return 0;
}

}  // namespace

int runDb(int argc, char** argv) {
    struct Sub {
        const char* name;
        int (*run)(int, char**);
    };
    static const Sub subs[] = {{"info", info},       {"check", check},     {"export", exportDb}, {"import", importDb},
                               {"merge", merge},     {"copy", copy},       {"migrate", migrate}, {"rename", rename},
                               {"delete", remove}};
    std::string want = argc > 1 ? argv[1] : "";
    for (const auto& s : subs)
        if (want == s.name) return s.run(argc, argv);
    throw Error("heft db: unknown subcommand '" + want + "' (info, check, export, import, merge, copy, migrate, rename, delete)");
}

}  // namespace heft::app
