#pragma once
// heft experiment live: the real-robot job proven on the network rig. It starts its own
// `heft sim-serve` processes with the faults of real devices, calibrates the hand-eye, trains the
// arm and teaches the cube live (each motion asked for), runs the same sessions in-process on the
// same seed, and compares them.
#include "app/cli_args.h"
#include "hw/settings.h"

namespace heft::app {

int runLiveExperiment(const Args& args, hw::Settings& settings);

}  // namespace heft::app
