#include "app/experiment_cli.h"

#include "app/cli_session.h"
#include "app/common.h"

#include <cstdio>

namespace heft::app {

hw::experiments::ExperimentHooks cliExperimentHooks() {
    installInterruptHandler();
    hw::experiments::ExperimentHooks hooks;
    static bool progressLineOpen = false;  // a result line ends the progress line on a terminal first
    hooks.progress = [](int step, int steps, const std::string& line) {
        progressStep(step, steps);
        if (!line.empty()) progress(line), progressLineOpen = true;
    };
    hooks.report = [](const std::string& line) {
        if (progressLineOpen) progressDone(), progressLineOpen = false;
        std::printf("%s\n", line.c_str());
    };
    hooks.stopRequested = [] { return interrupted(); };
    hooks.runSession = [](hw::TeachingSession& session) { return runCliSession(session); };
    hooks.runSessionInto = [](hw::TeachingSession& session, db::ObjectDatabase& database) { return runCliSession(session, database); };
    return hooks;
}

}  // namespace heft::app
