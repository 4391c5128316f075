#pragma once
// What an experiment tells the front end that runs it, and how it is stopped. The command line
// prints progress on stderr and stops on Ctrl-C (app/cli_session.h); the window drives a progress
// bar and its Cancel from the worker thread the experiment runs on (ui/experiment_runner.h).
#include "core/error.h"
#include "hw/session/teaching_session.h"

#include <functional>
#include <string>

namespace heft::hw::experiments {

struct ExperimentHooks {
    // Step k of n of the whole experiment, and what is being done (empty: the step only).
    std::function<void(int step, int steps, const std::string& line)> progress;
    // A line of the result as it is found (the command line prints it on standard output).
    std::function<void(const std::string& line)> report;
    // Polled between sessions, scenes and views, and by each session between frames.
    std::function<bool()> stopRequested;
    // How each teaching session runs (the command line: its progress lines and Ctrl-C); without
    // it, TeachingSession::run with the hooks above.
    std::function<SessionOutcome(TeachingSession&)> runSession;
    // The same for a session stored into a database as it runs (TeachingSession::runInto).
    std::function<SessionOutcome(TeachingSession&, db::ObjectDatabase&)> runSessionInto;
};

// A stop asked through ExperimentHooks::stopRequested: nothing the experiment writes at its end
// (its JSON, its databases) was written.
struct ExperimentStopped : Error {
    using Error::Error;
};

// The hooks as one experiment's steps use them.
class ExperimentProgress {
public:
    ExperimentProgress(const ExperimentHooks& hooks, std::string experiment, int steps)
        : hooks_(hooks), experiment_(std::move(experiment)), steps_(steps) {}
    void step(int k);                       // step k of the experiment's total
    void next() { step(done_ + 1); }
    void line(const std::string& text);     // a progress line at the current step
    void report(const std::string& text);   // a result line
    void stopIfAsked();                     // ExperimentStopped "interrupted: NAME was cancelled"
    SessionOutcome run(TeachingSession& session);
    SessionOutcome runInto(TeachingSession& session, db::ObjectDatabase& database);
    bool stopRequested() const { return hooks_.stopRequested && hooks_.stopRequested(); }
    const ExperimentHooks& hooks() const { return hooks_; }

private:
    SessionHooks sessionHooks();
    const ExperimentHooks& hooks_;
    std::string experiment_;
    int steps_ = 0, done_ = 0;
};

}  // namespace heft::hw::experiments
