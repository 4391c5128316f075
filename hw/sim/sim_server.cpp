#include "hw/sim/sim_server.h"

#include "core/error.h"
#include "hw/arm_drivers/arm_state_history.h"
#include "hw/arm_drivers/jsonl_arm_protocol.h"
#include "hw/arm_drivers/jsonl_arm_server.h"
#include "hw/arm_drivers/network_arm.h"
#include "hw/net/mjpeg_server.h"
#include "hw/sim/sim_rig.h"

#include "core/io/transform_json.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <cstdio>
#include <cmath>
#include <deque>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

namespace heft::hw::sim {

namespace {

constexpr const char* kStreamPath = "/stereo.mjpg";
constexpr const char* kTruthPath = "/truth.json";
constexpr const char* kPlacePath = "/place";
constexpr double kPoseWait_s = 0.05;  // a frame waits this long at most for the arm's pose at its time

void sleepUntil(double clock_s) {
    double left = clock_s - NetworkArm::now();
    if (left > 0) std::this_thread::sleep_for(std::chrono::duration<double>(left));
}

}  // namespace

struct SimServer::Impl {
    SimServeOptions options;
    SimParams sim;
    std::unique_ptr<SimRig> rig;
    std::unique_ptr<JsonLinesArmServer> armServer;
    net::MjpegServer camera;
    std::string host;

    mutable std::mutex poseMutex;
    ArmStateHistory poses{10.0};  // the served arm's true poses on the steady clock

    struct FileCloser {
        void operator()(std::FILE* f) const { std::fclose(f); }
    };
    std::unique_ptr<std::FILE, FileCloser> truthLog;

    struct Outgoing {
        double due_s;
        std::string jpeg;
    };
    std::mutex queueMutex;
    std::deque<Outgoing> queue;
    std::atomic<int64_t> rendered{0}, dropped{0}, late{0};

    Impl(const SimParams& s, const DriverParams& driver, SimServeOptions o)
        : options(std::move(o)), sim(s), rig(makeSimRig(sim)), camera(options.bind, options.cameraPort, kStreamPath) {
        if (options.latency_s < 0 || options.jitter_s < 0 || options.clockOffset_s < 0)
            throw Error("sim-serve: latency, jitter and clock offset must not be negative");
        if (!(options.drop >= 0 && options.drop < 1)) throw Error("sim-serve: --drop is a fraction in [0, 1)");
        if (options.clockOffset_s + options.latency_s > 5)
            throw Error("sim-serve: latency plus clock offset above 5 s is no camera a session could use");
        host = options.bind == "0.0.0.0" || options.bind.empty() ? "127.0.0.1" : options.bind;
        ServedSimArm served;
        served.limits = rig->arm().limits();
        served.home_m = rig->arm().truePosition();
        served.lag_s = sim.gripper_lag_s, served.noise_m = sim.gripper_noise_m;
        served.seed = unsigned(sim.seed) * 7919u + 13u;
        served.dropAfter_s = options.armDropAfter_s;
        served.onPose = [this](double clock_s, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
            std::lock_guard lock(poseMutex);
            poses.push({clock_s, p, q, false});
        };
        armServer = std::make_unique<JsonLinesArmServer>(options.bind, options.armPort, driver, 50.0, served);
        camera.setDocument(kTruthPath, "application/json", truth().dump(2));
        camera.setHandler(kPlacePath, [this](const std::string& query) { return place(query); });
        if (!options.truthLog.empty()) {
            truthLog.reset(std::fopen(options.truthLog.c_str(), "w"));
            if (!truthLog) throw Error("sim-serve: cannot write the truth log " + options.truthLog);
            std::fprintf(truthLog.get(), "clock_s,x,y,z,qw,qx,qy,qz,sent\n");
        }
    }

    // GET /place?object=K&x=X&y=Y&yaw=DEG[&object=...]: cubes of the set (K: sim.object_index's
    // images) standing on the table at (X, Y) m, turned by DEG about the vertical, in place of
    // those placed before; /place alone clears them. Taken in before the next frame renders.
    std::mutex placeMutex;
    std::optional<std::vector<ClutterObject>> toPlace;
    net::MjpegServer::Answer place(const std::string& query) {
        std::vector<ClutterObject> objects;
        std::stringstream ss(query);
        for (std::string pair; std::getline(ss, pair, '&');) {
            auto eq = pair.find('=');
            std::string key = pair.substr(0, eq), value = eq == std::string::npos ? "" : pair.substr(eq + 1);
            char* end = nullptr;
            double v = std::strtod(value.c_str(), &end);
            if (key.empty()) continue;
            if (value.empty() || *end || !std::isfinite(v))
                return {"400 Bad Request", "text/plain", "place: " + key + "='" + value + "' is not a number\n"};
            if (key == "object") objects.push_back({int(v), Eigen::Vector3d(0, 0, rig->scene().cubeSize / 2), 0, 0});
            else if (objects.empty()) return {"400 Bad Request", "text/plain", "place: object=K comes first\n"};
            else if (key == "x") objects.back().centre_m.x() = v;
            else if (key == "y") objects.back().centre_m.y() = v;
            else if (key == "yaw") objects.back().yaw_deg = v;
            else return {"400 Bad Request", "text/plain", "place: unknown key '" + key + "' (object, x, y, yaw)\n"};
        }
        std::lock_guard lock(placeMutex);
        toPlace = objects;
        return {"200 OK", "application/json", "{\"placed\":" + std::to_string(objects.size()) + "}\n"};
    }

    nlohmann::json truth() const {
        nlohmann::json t = {{"base_from_camera", transformJson(rig->baseFromCamera())},
                            {"frame_rate_hz", sim.frame_rate_hz},
                            {"latency_s", options.latency_s},
                            {"jitter_s", options.jitter_s},
                            {"drop", options.drop},
                            {"clock_offset_s", options.clockOffset_s},
                            {"injected_offset_s", options.injectedOffset_s(sim.gripper_lag_s)},
                            {"object", sim.object},
                            {"seed", sim.seed}};
        if (sim.object == "board") {
            t["gripper_from_board"] = transformJson(rig->gripperFromBoard());
            t["board_corners"] = sim.board_corners;
            t["board_square_m"] = sim.board_square_m;
        }
        return t;
    }

    // The camera: a frame every 1/fps on the steady clock, showing the served arm as it stood at
    // the frame's time (minus the clock offset), queued to go out after the latency and jitter.
    void renderLoop(const std::atomic<bool>& stop) {
        std::mt19937 rng(options.seed * 2654435761u + 1u);
        std::normal_distribution<double> jitter(0.0, options.jitter_s);
        std::uniform_real_distribution<double> uniform(0.0, 1.0);
        const double period = 1.0 / sim.frame_rate_hz, start = NetworkArm::now();
        double lastDue = 0;
        cv::Mat left, right, side;
        for (int64_t k = 0; !stop; ++k) {
            const double t = start + double(k) * period;
            sleepUntil(t);
            if (NetworkArm::now() - t > period) {  // the renderer fell a frame behind: skip, as a camera would not
                ++late;
                continue;
            }
            std::optional<ArmState> pose;
            for (double waited = 0; !stop; waited += 0.002) {
                {
                    std::lock_guard lock(poseMutex);
                    auto newest = poses.latest();
                    if ((newest && newest->time_s >= t) || waited > kPoseWait_s) pose = poses.at(t - options.clockOffset_s);
                }
                if (pose || waited > kPoseWait_s) break;
                std::this_thread::sleep_for(std::chrono::milliseconds(2));
            }
            if (!pose) continue;  // nothing served yet
            if (options.stallAfter_s > 0 && t - start > options.stallAfter_s) continue;  // a stalled camera
            {
                std::lock_guard lock(placeMutex);
                if (toPlace) rig->setPlacedObjects(*toPlace), toPlace.reset();
            }
            rig->arm().place(pose->position_m, pose->orientation);
            rig->renderAt(t - start, left, right, nullptr);
            ++rendered;
            const bool drop = options.drop > 0 && uniform(rng) < options.drop;
            if (truthLog) {
                const auto& p = pose->position_m;
                const auto& q = pose->orientation;
                std::fprintf(truthLog.get(), "%.6f,%.6f,%.6f,%.6f,%.9f,%.9f,%.9f,%.9f,%d\n", t - options.clockOffset_s, p.x(),
                             p.y(), p.z(), q.w(), q.x(), q.y(), q.z(), drop ? 0 : 1);
                std::fflush(truthLog.get());
            }
            if (drop) {
                ++dropped;
                continue;
            }
            cv::hconcat(left, right, side);
            std::vector<uchar> jpeg;
            cv::imencode(".jpg", side, jpeg, {cv::IMWRITE_JPEG_QUALITY, options.jpegQuality});
            // Rendered as the arm stood clockOffset_s earlier, sent latency_s after its time.
            double due = t + options.latency_s + (options.jitter_s > 0 ? jitter(rng) : 0.0);
            due = std::max(due, lastDue);
            lastDue = due;
            std::lock_guard lock(queueMutex);
            queue.push_back({due, std::string(jpeg.begin(), jpeg.end())});
        }
    }

    void sendLoop(const std::atomic<bool>& stop) {
        while (!stop) {
            double wait = 0.01;
            {
                std::lock_guard lock(queueMutex);
                if (!queue.empty()) wait = std::clamp(queue.front().due_s - NetworkArm::now(), 0.0, 0.01);
            }
            camera.serve(wait);
            for (;;) {
                Outgoing frame;
                {
                    std::lock_guard lock(queueMutex);
                    if (queue.empty() || queue.front().due_s > NetworkArm::now()) break;
                    frame = std::move(queue.front());
                    queue.pop_front();
                }
                camera.publish(frame.jpeg);
            }
        }
    }
};

SimServer::SimServer(const SimParams& sim, const DriverParams& driver, SimServeOptions options)
    : impl_(std::make_unique<Impl>(sim, driver, std::move(options))) {}

SimServer::~SimServer() = default;

std::string SimServer::armSpec() const { return "jsonl:" + impl_->host + ":" + std::to_string(impl_->armServer->port()); }

std::string SimServer::cameraSpec() const {
    return "stream:http://" + impl_->host + ":" + std::to_string(impl_->camera.port()) + kStreamPath;
}

std::string SimServer::truthUrl() const {
    return "http://" + impl_->host + ":" + std::to_string(impl_->camera.port()) + kTruthPath;
}

void SimServer::saveCalibration(const std::string& path) const { impl_->rig->calibration().save(path); }

void SimServer::run(const std::atomic<bool>& stop, const std::function<void(const std::string&)>& log) {
    // Three loops: the arm server, the camera's renderer, and (here) the stream's sender. One
    // that fails ends the others, and its error is rethrown.
    std::mutex failureMutex;
    std::exception_ptr failure;
    std::atomic<bool> halt{false};
    auto guarded = [&](std::function<void()> body) {
        return [&, body] {
            try {
                body();
            } catch (...) {
                std::lock_guard lock(failureMutex);
                if (!failure) failure = std::current_exception();
                halt = true;
            }
        };
    };
    std::thread watcher([&] {
        while (!stop && !halt) std::this_thread::sleep_for(std::chrono::milliseconds(20));
        halt = true;
    });
    std::thread arm(guarded([&] { impl_->armServer->run(halt, [&](const std::string& l) { log("arm: " + l); }); }));
    std::thread render(guarded([&] { impl_->renderLoop(halt); }));
    guarded([&] { impl_->sendLoop(halt); })();
    halt = true;
    watcher.join();
    arm.join();
    render.join();
    if (failure) std::rethrow_exception(failure);
}

SimServeCounts SimServer::counts() const {
    return {impl_->rendered, impl_->dropped, impl_->late, impl_->camera.framesPublished(), impl_->camera.framesMissed()};
}

}  // namespace heft::hw::sim
