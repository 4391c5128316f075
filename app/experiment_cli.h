#pragma once
// The command line's hooks for an experiment of hw/experiments: progress on stderr (JSON lines
// under HEFT_PROGRESS=jsonl), result lines on stdout, Ctrl-C stopping it between steps and frames.
#include "hw/experiments/experiment_hooks.h"

namespace heft::app {

// Installs the interrupt handler (app/cli_session.h) too.
hw::experiments::ExperimentHooks cliExperimentHooks();

}  // namespace heft::app
