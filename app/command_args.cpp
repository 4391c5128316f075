#include "app/command_args.h"

#include "core/error.h"

#include <sstream>
#include <vector>

namespace heft::app {

namespace {
std::string stripBrackets(std::string s) {
    while (!s.empty() && (s.front() == '[' || s.front() == '(')) s.erase(s.begin());
    return s;
}
}  // namespace

DeclaredOptions declaredOptions(const std::string& usage) {
    std::istringstream in(usage);
    std::vector<std::string> tokens;
    for (std::string t; in >> t;) tokens.push_back(stripBrackets(t));
    DeclaredOptions out;
    for (size_t i = 0; i < tokens.size(); ++i) {
        const std::string& t = tokens[i];
        if (t.rfind("--", 0) != 0) continue;
        size_t end = t.find_first_of("])|");
        std::string name = t.substr(2, end == std::string::npos ? std::string::npos : end - 2);
        bool closed = end != std::string::npos;  // "--curve]": nothing follows inside its brackets
        bool valued = !closed && i + 1 < tokens.size() && !tokens[i + 1].empty() && tokens[i + 1] != "|" &&
                      tokens[i + 1].rfind("--", 0) != 0 && tokens[i + 1] != "...]" && tokens[i + 1] != "...";
        (valued ? out.valued : out.flags).insert(name);
    }
    return out;
}

const char* pipelineUsage() {
    return "[--seed S] [--textures DIR] [--scene FILE] [--mode paper|improved] [--params FILE] [--set name=value ...]";
}

const Command& command(const std::string& name) {
    for (const auto& c : commands())
        if (name == c.name) return c;
    throw Error("no command '" + name + "'");
}

Args argsFor(const std::string& commandName, int argc, char** argv, int first, size_t maxPositional) {
    const Command& c = command(commandName);
    DeclaredOptions d = declaredOptions(c.usage);
    if (c.pipeline) {
        DeclaredOptions p = declaredOptions(pipelineUsage());
        d.valued.insert(p.valued.begin(), p.valued.end());
        d.flags.insert(p.flags.begin(), p.flags.end());
    }
    return Args(argc, argv, first, d.valued, d.flags, maxPositional);
}

}  // namespace heft::app
