#pragma once
// Two executables, one command table (app/commands.cpp). `heft` links only what recognition,
// teaching and the database need; the window, RGB-D (PCL) and the version report of every
// library are in `heft-full`, which `heft` becomes (exec, same process id) for those commands.
// Loading Qt, VTK and PCL costs every process 0.3 s and 86 MB before it does anything (335 shared
// libraries against 140; measured with `heft recognize`), which a robot recognising photo after
// photo, or a test suite running heft hundreds of times, pays each time.
#include <string>

namespace heft::app {

// What main() was given, kept for the hand-over.
void rememberProcessArguments(int argc, char** argv);

// heft: runs heft-full with this process's arguments in its place (never returns; an Error when
// heft-full cannot be found or run). heft-full: never called.
int runInHeftFull(int argc, char** argv);

// Where heft-full is: beside this executable (the build tree), or where `cmake --install` puts it.
std::string heftFullPath();

}  // namespace heft::app

// The command table names a command's function through this: heft-full runs it, heft hands over.
#ifdef HEFT_FULL_BUILD
#define HEFT_IN_FULL(run) run
#else
#define HEFT_IN_FULL(run) ::heft::app::runInHeftFull
#endif
