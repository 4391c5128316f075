#pragma once
// heft experiment fig8 (paper 1, Figure 8) and the JSON of a test-set score it shares with compare.
#include "app/cli_args.h"
#include "core/recog/test_set.h"
#include "hw/settings.h"

#include <nlohmann/json.hpp>

namespace heft::app {

int runFig8(const Args& args, hw::Settings& settings);
nlohmann::json scoreJson(const TestSetScore& score);

}  // namespace heft::app
