#pragma once
// The motion --square SIDE [--centre x,y,z] | --waypoints "x,y,z;..." [--speed V] asks of an arm
// (the centre defaults to where the arm stands), for `heft arm` and `heft record --arm`.
#include "app/cli_args.h"
#include "hw/arm.h"
#include "hw/settings.h"

#include <optional>

namespace heft::app {

// "x,y,z" in metres; throws heft::Error naming `what` (the option) when it is not.
Eigen::Vector3d parsePoint(const std::string& text, const std::string& what);

// Nothing when neither --square nor --waypoints is given; throws heft::Error on a malformed value.
std::optional<hw::MotionCommand> motionFromArgs(const Args& args, const hw::Settings& settings, const hw::Arm& arm);

}  // namespace heft::app
