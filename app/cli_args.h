#pragma once
// Command-line options of one `heft` command: --name value pairs, --flag switches and repeated
// --set name=value assignments. Unknown options are an error that names them.
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace heft::app {

class Args {
public:
    // `valued` lists options that take a value, `flags` those that do not; at most `maxPositional`
    // arguments without "--" (a stray one is an error that names it).
    Args(int argc, char** argv, int first, std::set<std::string> valued, std::set<std::string> flags,
         size_t maxPositional = 0);
    bool has(const std::string& name) const { return values_.count(name) || flags_.count(name); }
    std::string get(const std::string& name, const std::string& fallback) const;
    std::string require(const std::string& name) const;  // throws heft::Error when absent
    std::vector<std::string> getAll(const std::string& name) const;  // every value of a repeated option
    // An integer in [min, max] (counts are never negative unless a command says so).
    int getInt(const std::string& name, int fallback, int min = 0, int max = 1 << 30) const;
    double getDouble(const std::string& name, double fallback) const;  // throws on a non-number
    // A finite number in [min, max]; `unit` names it in the message ("px", "m").
    double getDouble(const std::string& name, double fallback, double min, double max, const std::string& unit) const;
    // Throws heft::Error when both options were given.
    void refuseTogether(const std::string& a, const std::string& b) const;
    const std::vector<std::string>& assignments() const { return sets_; }
    const std::vector<std::string>& positional() const { return positional_; }

private:
    std::map<std::string, std::string> values_;  // the last value of each
    std::map<std::string, std::vector<std::string>> all_;
    std::set<std::string> flags_;
    std::vector<std::string> sets_;
    std::vector<std::string> positional_;
};

}  // namespace heft::app
