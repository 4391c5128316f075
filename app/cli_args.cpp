#include "app/cli_args.h"

#include "core/error.h"

#include <cmath>
#include <cstdio>

#include <charconv>

namespace heft::app {

Args::Args(int argc, char** argv, int first, std::set<std::string> valued, std::set<std::string> flags,
           size_t maxPositional) {
    for (int i = first; i < argc; ++i) {
        std::string a = argv[i];
        if (a.rfind("--", 0) != 0) {
            if (positional_.size() >= maxPositional)
                throw Error("unexpected argument '" + a + "' (options start with --)");
            positional_.push_back(a);
            continue;
        }
        std::string name = a.substr(2), value;
        bool inlineValue = false;
        if (auto eq = name.find('='); eq != std::string::npos) {
            value = name.substr(eq + 1);
            name = name.substr(0, eq);
            inlineValue = true;
        }
        if (flags.count(name)) {
            if (inlineValue) throw Error("option --" + name + " takes no value");
            flags_.insert(name);
        } else if (valued.count(name)) {
            if (!inlineValue) {
                if (i + 1 >= argc) throw Error("option --" + name + " needs a value");
                value = argv[++i];
            }
            if (name == "set") sets_.push_back(value);
            else values_[name] = value, all_[name].push_back(value);
        } else {
            throw Error("unknown option --" + name);
        }
    }
}

std::string Args::get(const std::string& name, const std::string& fallback) const {
    auto it = values_.find(name);
    return it == values_.end() ? fallback : it->second;
}

std::vector<std::string> Args::getAll(const std::string& name) const {
    auto it = all_.find(name);
    return it == all_.end() ? std::vector<std::string>() : it->second;
}

std::string Args::require(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) throw Error("missing required option --" + name);
    return it->second;
}

int Args::getInt(const std::string& name, int fallback, int min, int max) const {
    auto it = values_.find(name);
    if (it == values_.end()) return fallback;
    int v = 0;
    const std::string& s = it->second;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size()) throw Error("--" + name + ": '" + s + "' is not an integer");
    if (v < min || v > max)
        throw Error("--" + name + ": " + s + " is out of range (" + std::to_string(min) + " to " + std::to_string(max) + ")");
    return v;
}

double Args::getDouble(const std::string& name, double fallback) const {
    auto it = values_.find(name);
    if (it == values_.end()) return fallback;
    const std::string& s = it->second;
    try {
        size_t used = 0;
        double v = std::stod(s, &used);
        if (used == s.size() && std::isfinite(v)) return v;
    } catch (const std::exception&) {
    }
    throw Error("--" + name + ": '" + s + "' is not a number");
}

double Args::getDouble(const std::string& name, double fallback, double min, double max, const std::string& unit) const {
    double v = getDouble(name, fallback);
    if (!(v >= min && v <= max)) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "--%s: %s is out of range (%g to %g %s)", name.c_str(), get(name, "").c_str(), min,
                      max, unit.c_str());
        throw Error(buf);
    }
    return v;
}

void Args::refuseTogether(const std::string& a, const std::string& b) const {
    if (has(a) && has(b)) throw Error("--" + a + " and --" + b + " cannot be given together");
}

}  // namespace heft::app
