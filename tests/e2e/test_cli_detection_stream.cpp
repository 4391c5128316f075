// heft recognize --source on the network rig's camera, each frame's detections served as JSON
// lines (docs/detection-stream.md): poses in the arm's base frame through a hand-eye file; a
// client that joins mid-stream, a slow one (its lines dropped and counted, nobody slowed) and
// eight at once.
#include "cli_runner.h"
#include "core/calib/hand_eye_file.h"
#include "hw/sim/sim_rig.h"
#include "sim_serve_fixture.h"

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <regex>
#include <thread>

extern char** environ;

using namespace heft::test;
namespace fs = std::filesystem;

namespace {

// A listening client on 127.0.0.1:port; `rcvbuf` > 0 makes its receive buffer that small.
int connectTo(int port, int rcvbuf = 0) {
    int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    if (rcvbuf > 0) ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(uint16_t(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
        ::close(fd);
        return -1;
    }
    return fd;
}

// Everything a client reads for `seconds`, split into lines.
std::vector<std::string> readLines(int fd, double seconds) {
    std::string all;
    timeval tv{0, 100000};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    char buf[4096];
    while (std::chrono::steady_clock::now() < end) {
        ssize_t n = ::recv(fd, buf, sizeof buf, 0);
        if (n > 0) all.append(buf, size_t(n));
        if (n == 0) break;
    }
    std::vector<std::string> lines;
    std::stringstream ss(all);
    for (std::string l; std::getline(ss, l);) lines.push_back(l);
    return lines;
}

}  // namespace

TEST(DetectionStream, ServesEachFramesDetectionsInTheArmsBaseFrame) {
    const fs::path dir = scratch("detection-stream");
    const fs::path db = dir / "objects.db";
    auto r = runHeft({"train-arm", "--db", db.string(), "--snapshots", "8"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = runHeft({"teach", "--object", "cube", "--db", db.string(), "--snapshots", "8"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    // The hand-eye file from the simulator's truth (calibrate-hand-eye is tested on its own).
    auto rig = heft::hw::sim::makeSimRig(heft::hw::sim::SimParams{});
    heft::HandEyeResult truth;
    truth.baseFromCamera = rig->baseFromCamera();
    heft::saveHandEye(heft::handEyeFileFor(truth, rig->calibration(), "simulated arm", "sim-serve"), (dir / "he.yml").string());

    SimServeProcess served;
    ASSERT_TRUE(served.ready()) << served.log();
    // The cube held still in the middle of the view.
    r = runHeft({"arm", "--arm", served.arm, "--waypoints", "0,-0.35,0.33", "--speed", "0.2"});
    ASSERT_EQ(r.exitCode, 0) << r.err;

    const std::string out = (dir / "out.txt").string(), err = (dir / "err.txt").string();
    std::string cmd = std::string("exec '") + HEFT_EXECUTABLE + "' recognize --db '" + db.string() + "' --source '" + served.camera +
                      "' --calib '" + served.calib + "' --hand-eye '" + (dir / "he.yml").string() +
                      "' --serve 0 --serve-buffer-kb 4 --frames 100 --json '" + (dir / "stream.json").string() + "' > '" + out +
                      "' 2> '" + err + "'";
    const char* argv[] = {"sh", "-c", cmd.c_str(), nullptr};
    pid_t pid = -1;
    posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ);
    std::smatch m;
    std::string text;
    for (int i = 0; i < 400 && !std::regex_search(text, m, std::regex("detections: tcp:127.0.0.1:([0-9]+)")); ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        text = readText(out);
    }
    ASSERT_FALSE(m.empty()) << text << readText(err);
    const int port = std::stoi(m[1]);
    int slow = connectTo(port, 2048);  // connects and never reads
    ASSERT_GE(slow, 0);
    std::vector<int> eight;
    for (int i = 0; i < 8; ++i) eight.push_back(connectTo(port));
    std::vector<std::vector<std::string>> got(8);
    std::vector<std::thread> readers;
    for (int i = 0; i < 8; ++i) readers.emplace_back([&, i] { got[size_t(i)] = readLines(eight[size_t(i)], 6.0); });
    std::this_thread::sleep_for(std::chrono::seconds(3));
    int late = connectTo(port);  // mid-stream
    auto lateLines = readLines(late, 3.0);
    for (auto& t : readers) t.join();
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << readText(err);
    for (int fd : eight) ::close(fd);
    ::close(late), ::close(slow);

    for (const auto& lines : got) {
        ASSERT_GE(lines.size(), 5u) << "each of the eight clients gets the greeting and the frames";
        EXPECT_NE(lines[0].find("heft-detections/1"), std::string::npos) << lines[0];
    }
    ASSERT_GE(lateLines.size(), 2u);
    EXPECT_NE(lateLines[0].find("heft-detections/1"), std::string::npos);
    EXPECT_GT(nlohmann::json::parse(lateLines[1])["frame"].get<int>(), 0) << "the late client gets the frames from then on";
    // A frame's line: the cube near where the served arm holds it, in the arm's base frame.
    int seen = 0;
    for (size_t i = 1; i < got[0].size(); ++i) {
        auto j = nlohmann::json::parse(got[0][i]);
        for (const auto& d : j["detections"]) {
            if (d["object"] != "cube" || !d.contains("position_base_m")) continue;
            ++seen;
            Eigen::Vector3d p(d["position_base_m"][0].get<double>(), d["position_base_m"][1].get<double>(),
                              d["position_base_m"][2].get<double>());
            EXPECT_LT((p - Eigen::Vector3d(0, -0.35, 0.33)).norm(), 0.06) << "within the cube's half-diagonal: " << d.dump();
        }
    }
    EXPECT_GT(seen, 0) << got[0].size() << " lines";
    auto j = readJson(dir / "stream.json");
    EXPECT_EQ(j["frames"].get<int>(), 100);
    EXPECT_GE(j["serve"]["clients_served"].get<int>(), 10);
    EXPECT_GT(j["serve"]["lines_dropped"].get<int>(), 0) << "the slow client's lines are dropped and counted";
}
