#pragma once
// What every networked arm driver shares: the limits checked before anything is sent, an I/O
// thread that reads the arm's state and sends heartbeats, a watchdog that stops the arm when its
// state stops arriving, and the pose history for the camera's timestamps. The protocol (JSON
// lines, Universal Robots) supplies the messages.
#include "hw/arm.h"
#include "hw/arm_drivers/arm_state_history.h"
#include "hw/arm_drivers/driver_params.h"

#include <atomic>
#include <mutex>
#include <string>
#include <thread>

namespace heft::hw {

class NetworkArm : public Arm {
public:
    ~NetworkArm() override;
    std::string name() const override { return name_; }
    ArmState state() const override;
    const ArmLimits& limits() const override { return limits_; }
    // Refuses (heft::Error, nothing sent) a command outside the limits, or when disconnected.
    void execute(const MotionCommand& command) override;
    void stop() override;
    bool busy() const override { return busy_; }
    std::optional<ArmState> stateAt(double t_s) const override;  // t_s minus driver.latency_s
    std::string fault() const override;
    bool connected() const override { return connected_; }
    // Seconds on the clock every state and frame timestamp uses (steady).
    static double now();

protected:
    NetworkArm(std::string name, DriverParams params);
    void startIo();     // the last line of a driver's constructor
    void stopIo();      // the first line of a driver's destructor
    // Waits until the arm has reported where it is; false when it has not within timeout_s.
    bool waitForFirstState(double timeout_s) const;
    // Protocol hooks. pollState runs on the I/O thread: it waits up to timeout_s for messages and
    // hands each state to onState; false when the connection is gone.
    virtual bool pollState(double timeout_s) = 0;
    virtual bool sendHeartbeat() = 0;
    virtual bool sendMotion(const MotionCommand& command) = 0;
    virtual bool sendStop() = 0;
    void onState(ArmState s);              // stamps it with now()
    void onFault(const std::string& why);  // the arm is stopped and the driver disconnected
    void onRefused(const std::string& why);  // the arm refused a command; it stays connected
    const DriverParams& params() const { return params_; }
    std::mutex sendMutex_;  // one message at a time on the wire

private:
    void ioLoop();
    std::string name_;
    DriverParams params_;
    ArmLimits limits_;
    mutable std::mutex stateMutex_;
    ArmStateHistory history_;
    std::string fault_;
    double lastState_s_ = 0;
    std::atomic<bool> connected_{true}, busy_{false}, running_{false}, motionSeen_{false};
    std::atomic<double> commandSent_s_{0};
    Eigen::Vector3d target_m_ = Eigen::Vector3d::Zero();  // the running move's last waypoint
    std::atomic<double> moveDeadline_s_{0};
    std::thread io_;
};

// Seconds a move takes at its speed and acceleration from `from` (trapezoidal segments).
double plannedDuration(const MotionCommand& command, const Eigen::Vector3d& from);

// "jsonl:HOST:PORT" or "ur:HOST[:SECONDARY_PORT:REALTIME_PORT]". Throws heft::Error naming the spec.
std::unique_ptr<Arm> connectArm(const std::string& spec, const DriverParams& params);

}  // namespace heft::hw
