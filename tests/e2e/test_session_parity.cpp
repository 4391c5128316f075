// One teaching session for both front ends: the same session taught from the command line and
// from the window (`heft gui --script`) on the same seed stores the same snapshots, the same
// source and the same parameters.
#include "cli_runner.h"

#include <gtest/gtest.h>

#include <fstream>

using namespace heft::test;

namespace {

// What a session stored, without the moments it ran at.
nlohmann::json storedSessions(const std::filesystem::path& db) {
    auto json = db.parent_path() / (db.stem().string() + ".json");
    auto e = runHeft({"db", "export", db.string(), "--json", json.string()});
    EXPECT_EQ(e.exitCode, 0) << e.err;
    nlohmann::json sessions = readJson(json)["sessions"];
    for (auto& s : sessions) s.erase("started"), s.erase("ended"), s.erase("id");
    return sessions;
}

}  // namespace

TEST(SessionParity, TheCliAndTheWindowStoreTheSameSession) {
    auto dir = scratch("parity");
    auto cli = dir / "cli.heftdb", gui = dir / "gui.heftdb";
    const std::vector<std::string> rig = {"--snapshots", "3", "--set", "sim.seed=4", "--set", "sim.object_index=2"};
    auto train = rig, teach = rig;
    train.insert(train.begin(), {"train-arm", "--db", cli.string()});
    teach.insert(teach.begin(), {"teach", "--object", "box", "--db", cli.string()});
    auto t = runHeft(train);
    ASSERT_EQ(t.exitCode, 0) << t.err;
    auto o = runHeft(teach);
    ASSERT_EQ(o.exitCode, 0) << o.err;

    auto script = dir / "run.script";
    std::ofstream(script) << "database " << gui.string() << "\nsnapshots 3\nset sim.seed=4\nset sim.object_index=2\n"
                          << "train-arm\nteach box\nquit\n";
    auto g = runInXvfb("1280x800", {"gui", "--script", script.string()}, dir / "config");
    ASSERT_EQ(g.exitCode, 0) << g.out << g.err;

    nlohmann::json a = storedSessions(cli), b = storedSessions(gui);
    ASSERT_EQ(a.size(), 2u);
    ASSERT_EQ(b.size(), a.size());
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(b[i]["kind"], a[i]["kind"]);
        EXPECT_EQ(b[i]["object"], a[i]["object"]);
        EXPECT_EQ(b[i]["source"], a[i]["source"]);
        EXPECT_EQ(b[i]["parameters"], a[i]["parameters"]) << "the window stored other parameters than the CLI";
        EXPECT_NE(a[i]["parameters"].get<std::string>(), "{}");
        EXPECT_EQ(b[i]["frames"], a[i]["frames"]);
        ASSERT_EQ(b[i]["snapshots"].size(), 3u);
        EXPECT_TRUE(b[i]["snapshots"] == a[i]["snapshots"]) << "session " << i << " stored other snapshots";
    }
}
