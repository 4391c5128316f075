#pragma once
// heft experiment fig8 (paper 1, Figure 8).
#include "app/cli_args.h"
#include "hw/settings.h"

namespace heft::app {

int runFig8(const Args& args, hw::Settings& settings);

}  // namespace heft::app
