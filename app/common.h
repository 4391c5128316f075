#pragma once
// Helpers shared by the commands.
#include "app/cli_args.h"
#include "core/stereo_matcher.h"
#include "hw/settings.h"

#include <nlohmann/json.hpp>

#include <string>

namespace heft::app {

// Applies --params FILE, the shorthand options (--seed, --textures, --scene, --mode) and every
// --set, then validates every parameter: a value a stage would refuse is refused before any work.
// `shorthands`: this command's own options that are a parameter by another name (option, parameter),
// applied through the registry (its bounds and messages) before every --set.
void applySettings(hw::Settings& settings, const Args& args,
                   const std::vector<std::pair<std::string, std::string>>& shorthands = {});
// The {name: value} object of a parameters file: `heft params --json` output, a session's stored
// parameters, or an exported session ({"parameters": {...}}).
std::string readParamsFile(const std::string& path);
nlohmann::json featureJson(const StereoFeature& f);
// Prints a one-line progress report to stderr, overwriting the previous one on a terminal. With
// HEFT_PROGRESS=jsonl each report is one JSON line {"progress": LINE, "step": K, "steps": N}
// instead (what the window's experiment runner reads), K of N set by progressStep.
void progress(const std::string& line);
// Where a long command stands, in its own units (sessions, test images): carried by the JSON lines.
void progressStep(int step, int steps);
void progressDone();
// A line said once (not overwritten by the next progress line): where a resumed session goes on.
void note(const std::string& line);

}  // namespace heft::app
