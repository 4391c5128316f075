#pragma once
// A command's options are declared once, in its usage line in the command table (commands.cpp):
// "--name VALUE" takes a value, "--name" alone (followed by another option, "|" or "]") is a
// switch. Args accepts exactly those (and, for pipeline commands, the shared pipeline options),
// and --help prints the same line, so an accepted option can never be missing from the help.
#include "app/cli_args.h"
#include "app/commands.h"

#include <set>
#include <string>

namespace heft::app {

struct DeclaredOptions {
    std::set<std::string> valued, flags;
};
DeclaredOptions declaredOptions(const std::string& usage);
// The options every pipeline command takes, as a usage fragment.
const char* pipelineUsage();
const Command& command(const std::string& name);
// Parses argv[first..] against the named command's declared options.
Args argsFor(const std::string& commandName, int argc, char** argv, int first = 1, size_t maxPositional = 0);

}  // namespace heft::app
