#pragma once
// What the command line adds to a teaching session (hw/session/teaching_session.h): progress
// lines on stderr, and Ctrl-C / SIGTERM stopping it cleanly (what was stored stays stored).
#include "hw/session/teaching_session.h"

namespace heft::app {

// Installs SIGINT/SIGTERM handlers that stop a running session between frames.
void installInterruptHandler();
bool interrupted();
// Progress on stderr and the interrupt handler's stop.
hw::SessionHooks cliHooks();
// Runs the session; a stop by SIGINT/SIGTERM becomes heft::Error "interrupted: ..." (exit 1).
hw::SessionOutcome runCliSession(hw::TeachingSession& session);
hw::SessionOutcome runCliSession(hw::TeachingSession& session, db::ObjectDatabase& database);

}  // namespace heft::app
