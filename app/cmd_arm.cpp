// arm and arm-server: drive a real (or served simulated) arm through its driver from the command
// line, with the driver's limits and watchdog, and Ctrl-C as an emergency stop.
#include "app/arm_motion.h"
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "app/cli_session.h"
#include "core/error.h"
#include "hw/arm_drivers/jsonl_arm.h"
#include "hw/arm_drivers/jsonl_arm_server.h"
#include "hw/arm_drivers/network_arm.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>

namespace heft::app {

Eigen::Vector3d parsePoint(const std::string& text, const std::string& what) {
    std::stringstream ss(text);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) {
        try {
            size_t used = 0;
            v.push_back(std::stod(cell, &used));
            if (used != cell.size()) throw std::invalid_argument("trailing");
        } catch (const std::exception&) {
            throw Error(what + ": '" + text + "' is not x,y,z in metres");
        }
    }
    if (v.size() != 3) throw Error(what + ": '" + text + "' is not x,y,z in metres");
    return {v[0], v[1], v[2]};
}


std::optional<hw::MotionCommand> motionFromArgs(const Args& args, const hw::Settings& settings, const hw::Arm& arm) {
    hw::MotionCommand m;
    if (args.has("square")) {
        double side = args.getDouble("square", 0);
        Eigen::Vector3d centre = args.has("centre") ? parsePoint(args.require("centre"), "--centre") : arm.state().position_m;
        m = hw::squarePath(centre, side, 0.1);
    } else if (args.has("waypoints")) {
        std::stringstream ss(args.require("waypoints"));
        std::string p;
        while (std::getline(ss, p, ';'))
            if (!p.empty()) m.waypoints_m.push_back(parsePoint(p, "--waypoints"));
    } else {
        return std::nullopt;
    }
    m.speed_mps = args.getDouble("speed", 0.1);
    m.acceleration_mps2 = settings.driver.acceleration_mps2;
    return m;
}

namespace {

void printState(const ArmState& s) {
    std::printf("gripper (%+.4f %+.4f %+.4f) m, orientation wxyz (%.3f %.3f %.3f %.3f), %s\n", s.position_m.x(),
                s.position_m.y(), s.position_m.z(), s.orientation.w(), s.orientation.x(), s.orientation.y(),
                s.orientation.z(), s.moving ? "moving" : "standing");
}

}  // namespace

int runArm(int argc, char** argv) {
    Args args = argsFor("arm", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    std::unique_ptr<hw::Arm> arm = hw::connectArm(args.require("arm"), settings.driver);
    std::printf("connected to %s\n", arm->name().c_str());
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the first states
    printState(arm->state());
    auto motion = motionFromArgs(args, settings, *arm);
    if (!motion) return 0;
    installInterruptHandler();
    arm->execute(*motion);  // refused here, before anything is sent, when it breaks a limit
    double timeout = args.getDouble("timeout", 120);
    auto t0 = std::chrono::steady_clock::now();
    while (arm->busy()) {
        if (interrupted()) {
            arm->stop();
            std::cerr << "heft arm: interrupted: emergency stop sent\n";
            printState(arm->state());
            return 3;
        }
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout) {
            arm->stop();
            throw Error("the motion did not finish within --timeout " + std::to_string(timeout) + " s: arm stopped");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        const ArmState s = arm->state();
        char line[128];
        std::snprintf(line, sizeof line, "arm: (%+.3f %+.3f %+.3f) m", s.position_m.x(), s.position_m.y(), s.position_m.z());
        progress(line);
    }
    progressDone();
    if (!arm->fault().empty()) throw Error(arm->name() + ": " + arm->fault());
    std::printf("motion done: ");
    printState(arm->state());
    return 0;
}

int runArmServer(int argc, char** argv) {
    Args args = argsFor("arm-server", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    std::string bind = args.get("bind", "127.0.0.1");  // loopback unless asked otherwise
    hw::JsonLinesArmServer server(bind, args.getInt("port", 7070, 0, 65535), settings.driver);  // 0: any free port
    std::printf("heft arm-server: the simulated arm on %s:%d (%s); Ctrl-C ends it\n", bind.c_str(), server.port(),
                hw::kArmProtocol);
    std::fflush(stdout);
    installInterruptHandler();
    std::atomic<bool> stop{false};
    std::thread watcher([&] {
        while (!interrupted()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
        stop = true;
    });
    server.run(stop, [](const std::string& l) {
        std::printf("arm-server: %s\n", l.c_str());
        std::fflush(stdout);
    });
    watcher.join();
    return 0;
}

}  // namespace heft::app
