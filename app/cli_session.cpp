#include "app/cli_session.h"

#include "app/common.h"

#include <atomic>
#include <csignal>

namespace heft::app {

namespace {
std::atomic<bool> gInterrupted{false};
extern "C" void onSignal(int) { gInterrupted = true; }

template <class Run>
hw::SessionOutcome interruptible(Run run) {
    try {
        hw::SessionOutcome out = run();
        progressDone();
        return out;
    } catch (const hw::SessionStopped& e) {
        progressDone();
        throw Error(std::string("interrupted: the session was cancelled, ") + e.what());
    } catch (...) {
        progressDone();
        throw;
    }
}
}  // namespace

void installInterruptHandler() {
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
}

bool interrupted() { return gInterrupted.load(); }

hw::SessionHooks cliHooks() {
    hw::SessionHooks hooks;
    hooks.progress = [](const std::string& line) { progress(line); };
    hooks.note = [](const std::string& line) { note(line); };
    hooks.stopRequested = [] { return interrupted(); };
    return hooks;
}

hw::SessionOutcome runCliSession(hw::TeachingSession& session) {
    return interruptible([&] { return session.run(cliHooks()); });
}

hw::SessionOutcome runCliSession(hw::TeachingSession& session, db::ObjectDatabase& database) {
    return interruptible([&] { return session.runInto(database, cliHooks()); });
}

}  // namespace heft::app
