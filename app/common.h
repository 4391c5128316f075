#pragma once
// Helpers shared by the commands.
#include "app/cli_args.h"
#include "core/stereo_matcher.h"
#include "hw/settings.h"

#include <nlohmann/json.hpp>

#include <string>

namespace heft::app {

// Applies the shorthand options (--seed, --textures, --scene, --mode) and then every --set.
void applySettings(hw::Settings& settings, const Args& args);
// The options every command that builds a pipeline understands.
std::set<std::string> pipelineOptions(std::set<std::string> more);
nlohmann::json featureJson(const StereoFeature& f);
// Every parameter's value, as a session records what it ran with.
nlohmann::json settingsJson(hw::Settings& settings);
// Prints a one-line progress report to stderr, overwriting the previous one on a terminal.
void progress(const std::string& line);
void progressDone();

}  // namespace heft::app
