// heft arm and heft record --arm against `heft arm-server` (the simulated arm served over Heft's
// JSON-lines protocol on loopback), as a user would run them: limits refused, Ctrl-C stops the
// arm, a recording carries the arm's pose at each frame.
#include "cli_runner.h"

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

using namespace heft::test;
namespace fs = std::filesystem;

namespace {

// `heft arm-server` on a port of its own, for the life of the object.
class ArmServer {
public:
    ArmServer() {
        port_ = 20000 + int(::getpid() % 20000);
        log_ = scratch("arm-server-" + std::to_string(port_)) / "server.log";
        std::string cmd = std::string("exec '") + HEFT_EXECUTABLE + "' arm-server --port " + std::to_string(port_) +
                          " > '" + log_.string() + "' 2>&1";
        const char* argv[] = {"sh", "-c", cmd.c_str(), nullptr};
        posix_spawn(&pid_, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ);
        for (int i = 0; i < 600 && log().find("Ctrl-C") == std::string::npos; ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        EXPECT_NE(log().find("Ctrl-C"), std::string::npos) << "heft arm-server did not start within 30 s: " << log();
    }
    ~ArmServer() {
        ::kill(pid_, SIGINT);
        int status = 0;
        ::waitpid(pid_, &status, 0);
    }
    std::string spec() const { return "jsonl:127.0.0.1:" + std::to_string(port_); }
    std::string log() const {
        std::ifstream in(log_);
        return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    }

private:
    pid_t pid_ = -1;
    int port_ = 0;
    fs::path log_;
};

}  // namespace

TEST(CliArm, DrivesTheServedArmWithinItsLimits) {
    ArmServer server;
    ASSERT_NE(server.log().find("127.0.0.1"), std::string::npos) << server.log();
    auto r = runHeft({"arm", "--arm", server.spec(), "--state"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("gripper (+0.0000 +0.0000 +0.4250) m"), std::string::npos) << r.out;
    r = runHeft({"arm", "--arm", server.spec(), "--square", "0.06", "--speed", "0.2"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("motion done: gripper (-0.0300 +0.0000 +0.3950) m"), std::string::npos) << r.out;
    // Outside the workspace, too fast: refused before anything is sent.
    r = runHeft({"arm", "--arm", server.spec(), "--square", "2"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("refused before sending"), std::string::npos) << r.err;
    r = runHeft({"arm", "--arm", server.spec(), "--square", "0.06", "--speed", "0.9"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("exceeds the arm's limit"), std::string::npos) << r.err;
    EXPECT_EQ(server.log().find("move through 5 waypoints", server.log().find("move through 5 waypoints") + 1),
              std::string::npos)
        << "only the one valid motion may reach the arm:\n" << server.log();
    // Bad specs and no arm: clear messages.
    r = runHeft({"arm", "--arm", "kuka:1.2.3.4", "--state"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("jsonl:HOST:PORT"), std::string::npos) << r.err;
    r = runHeft({"arm", "--arm", "jsonl:127.0.0.1:1", "--state"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("cannot connect"), std::string::npos) << r.err;
}

TEST(CliArm, CtrlCStopsTheArm) {
    ArmServer server;
    // A slow square of 0.3 m: Ctrl-C once it moves (its first progress line), not after a fixed
    // delay: on a loaded machine heft may not have installed its handler by then, and a SIGINT to
    // a background job before that is ignored.
    auto r = runHeftKilledAfter({"arm", "--arm", server.spec(), "--square", "0.3", "--speed", "0.05"}, "arm: (", 1, "INT");
    EXPECT_EQ(r.exitCode, 3) << r.err;
    EXPECT_NE(r.err.find("emergency stop"), std::string::npos) << r.err;
    for (int i = 0; i < 40 && server.log().find("stop\n") == std::string::npos; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_NE(server.log().find("arm-server: stop"), std::string::npos) << server.log();
}

TEST(CliArm, RecordingCarriesTheArmsPoseAtEachFrame) {
    HEFT_SKIP_WITHOUT("stereo/euroc-micro/mav0");
    ArmServer server;
    fs::path dir = scratch("record-arm") / "rec";
    auto r = runHeft({"record", "--source", "euroc:" + shared("stereo/euroc-micro").string(), "--out", dir.string(),
                      "--arm", server.spec(), "--square", "0.04", "--speed", "0.2", "--frames", "12"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::ifstream csv(dir / "frames.csv");
    std::string line;
    std::getline(csv, line);
    int rows = 0, withArm = 0;
    while (std::getline(csv, line)) {
        ++rows;
        if (line.find(",,") == std::string::npos) ++withArm;
    }
    EXPECT_GE(rows, 3);
    EXPECT_EQ(withArm, rows) << "every frame gets the arm's pose at its time";
    std::ifstream meta(dir / "meta.yml");
    std::string m((std::istreambuf_iterator<char>(meta)), std::istreambuf_iterator<char>());
    EXPECT_NE(m.find("arm_speed_mps"), std::string::npos) << m;
    EXPECT_NE(m.find("workspace_min_m"), std::string::npos) << m;
    // --arm with the simulated rig, --square without an arm: refused.
    r = runHeft({"record", "--source", "sim", "--out", (dir.parent_path() / "x").string(), "--arm", server.spec()});
    EXPECT_EQ(r.exitCode, 2);
    r = runHeft({"record", "--source", "euroc:" + shared("stereo/euroc-micro").string(), "--out",
                 (dir.parent_path() / "y").string(), "--square", "0.1"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("--square needs --arm"), std::string::npos) << r.err;
}
