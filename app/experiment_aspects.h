#pragma once
// heft experiment aspects (issue 22): all-aspect teaching against the paper's square.
#include "app/cli_args.h"
#include "hw/settings.h"

namespace heft::app {

int runAspects(const Args& args, hw::Settings& settings);

}  // namespace heft::app
