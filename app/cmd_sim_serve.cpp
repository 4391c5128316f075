// heft sim-serve: the simulated rig served as network devices (an arm over heft-arm/1 and a
// stereo camera as MJPEG over HTTP), with the faults of real ones, for live sessions without hardware.
#include "app/cli_session.h"
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "core/error.h"
#include "hw/arm_drivers/jsonl_arm_protocol.h"
#include "hw/sim/sim_server.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

namespace heft::app {

int runSimServe(int argc, char** argv) {
    Args args = argsFor("sim-serve", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    hw::sim::SimServeOptions o;
    o.bind = args.get("bind", "127.0.0.1");
    o.armPort = args.getInt("arm-port", 0, 0, 65535);
    o.cameraPort = args.getInt("camera-port", 0, 0, 65535);
    o.latency_s = args.getDouble("latency-ms", 0, 0, 5000, "ms") / 1000.0;
    o.jitter_s = args.getDouble("jitter-ms", 0, 0, 1000, "ms") / 1000.0;
    o.drop = args.getDouble("drop", 0, 0, 0.95, "of the frames");
    o.clockOffset_s = args.getDouble("clock-offset-s", 0, 0, 5, "s");
    o.jpegQuality = args.getInt("jpeg-quality", 95, 10, 100);
    o.stallAfter_s = args.getDouble("stall-after-s", 0, 0, 1e6, "s");
    o.armDropAfter_s = args.getDouble("arm-drop-after-s", 0, 0, 1e6, "s");
    o.truthLog = args.get("truth-log", "");
    o.seed = unsigned(settings.sim.seed);
    std::string calibPath = args.get("calib-out", "");
    if (calibPath.empty()) {
        auto dir = std::filesystem::temp_directory_path() / ("heft-sim-serve-" + std::to_string(::getpid()));
        std::filesystem::create_directories(dir);
        calibPath = (dir / "calib.yml").string();
    }
    hw::sim::SimServer server(settings.sim, settings.driver, o);
    server.saveCalibration(calibPath);
    // The lines scripts read: the specs --arm, --source and --calib take.
    std::printf("arm: %s\ncamera: %s\ncalib: %s\ntruth: %s\n", server.armSpec().c_str(), server.cameraSpec().c_str(),
                calibPath.c_str(), server.truthUrl().c_str());
    std::fflush(stdout);
    installInterruptHandler();
    std::atomic<bool> stop{false};
    std::thread watcher([&] {
        while (!interrupted() && !stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
        stop = true;
    });
    try {
        server.run(stop, [](const std::string& line) { std::cerr << "sim-serve: " << line << "\n"; });
    } catch (...) {
        stop = true;
        watcher.join();
        throw;
    }
    watcher.join();
    auto c = server.counts();
    std::cerr << "sim-serve: " << c.rendered << " frames rendered, " << c.dropped << " dropped (--drop), " << c.late
              << " skipped while the renderer was behind, " << c.published << " published, " << c.missedByClients
              << " missed by slow clients\n";
    return 0;
}

}  // namespace heft::app
