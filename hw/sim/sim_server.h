#pragma once
// The simulated rig served the way real devices appear on a network (`heft sim-serve`): its arm
// over heft-arm/1 (as `heft arm-server`) and its stereo camera as an MJPEG stream over HTTP of
// side-by-side frames (the format of USB stereo cameras, opened by OpenCV's FFmpeg back end),
// rendering what the served arm does. Faults of real devices are injected on the camera side.
#include "hw/arm_drivers/driver_params.h"
#include "hw/sim/sim_params.h"

#include <Eigen/Geometry>

#include <atomic>
#include <functional>
#include <memory>
#include <string>

namespace heft::hw::sim {

struct SimServeOptions {
    std::string bind = "127.0.0.1";  // loopback unless asked otherwise
    int armPort = 0, cameraPort = 0;  // 0: free ones
    // Faults. The stream carries no timestamps (an IP camera through FFmpeg has none to give),
    // so a clock offset between camera and arm shows as the frames showing the world that much
    // earlier than they arrive, on top of the latency.
    double latency_s = 0;      // a frame reaches the network this long after its capture
    double jitter_s = 0;       // plus a random delay of this standard deviation (frames stay in order)
    double drop = 0;           // fraction of frames never sent
    double clockOffset_s = 0;  // the camera's clock behind the arm's
    double stallAfter_s = 0;     // the camera stops sending (its connection stays open) this long after the start (0: never)
    double armDropAfter_s = 0;   // the arm server drops its connections and takes no more this long after the start (0: never)
    int jpegQuality = 95;
    // Evaluation: every rendered frame's scene time (the steady clock the arm's states are on) and
    // the gripper's true pose in it, one CSV line each (clock_s,x,y,z,qw,qx,qy,qz,sent).
    std::string truthLog;
    unsigned seed = 1;         // of the faults
    // The delay a receiver measures between a frame's arrival and the arm states it shows.
    double injectedOffset_s(double armLag_s) const { return latency_s + clockOffset_s - armLag_s; }
};

struct SimServeCounts {
    int64_t rendered = 0, dropped = 0, late = 0, published = 0, missedByClients = 0;
};

class SimServer {
public:
    // Builds the rig and binds both ports; throws heft::Error (a bad option, a port in use).
    SimServer(const SimParams& sim, const DriverParams& driver, SimServeOptions options);
    ~SimServer();
    std::string armSpec() const;     // jsonl:HOST:PORT
    std::string cameraSpec() const;  // stream:http://HOST:PORT/stereo.mjpg
    std::string truthUrl() const;    // http://HOST:PORT/truth.json
    void saveCalibration(const std::string& path) const;
    // Serves until `stop` is true. `log` gets one line per event (any thread).
    void run(const std::atomic<bool>& stop, const std::function<void(const std::string&)>& log);
    SimServeCounts counts() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace heft::hw::sim
