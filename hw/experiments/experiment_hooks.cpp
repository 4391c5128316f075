#include "hw/experiments/experiment_hooks.h"

namespace heft::hw::experiments {

void ExperimentProgress::step(int k) {
    done_ = k;
    if (hooks_.progress) hooks_.progress(done_, steps_, "");
}

void ExperimentProgress::line(const std::string& text) {
    if (hooks_.progress) hooks_.progress(done_, steps_, text);
}

void ExperimentProgress::report(const std::string& text) {
    if (hooks_.report) hooks_.report(text);
}

void ExperimentProgress::stopIfAsked() {
    if (hooks_.stopRequested && hooks_.stopRequested())
        throw ExperimentStopped("interrupted: " + experiment_ + " was cancelled");
}

SessionOutcome ExperimentProgress::run(TeachingSession& session) {
    stopIfAsked();
    if (hooks_.runSession) return hooks_.runSession(session);
    return session.run(sessionHooks());
}

SessionOutcome ExperimentProgress::runInto(TeachingSession& session, db::ObjectDatabase& database) {
    stopIfAsked();
    if (hooks_.runSessionInto) return hooks_.runSessionInto(session, database);
    return session.runInto(database, sessionHooks());
}

SessionHooks ExperimentProgress::sessionHooks() {
    SessionHooks s;
    s.progress = [this](const std::string& text) { line(text); };
    s.stopRequested = hooks_.stopRequested;
    return s;
}

}  // namespace heft::hw::experiments
