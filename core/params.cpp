#include "core/params.h"

#include "core/error.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace heft {

std::string paramToString(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}
std::string paramToString(int v) { return std::to_string(v); }
std::string paramToString(bool v) { return v ? "true" : "false"; }
std::string paramToString(const std::string& v) { return v; }

const char* paramTypeName(double) { return "real"; }
const char* paramTypeName(int) { return "integer"; }
const char* paramTypeName(bool) { return "bool"; }
const char* paramTypeName(const std::string&) { return "text"; }

void paramParse(std::string_view text, const std::string& name, double& out) {
    std::string s(text);
    char* end = nullptr;
    double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v))
        throw Error("parameter " + name + ": '" + s + "' is not a finite number");
    out = v;
}

void paramParse(std::string_view text, const std::string& name, int& out) {
    int v = 0;
    auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || ec != std::errc() || ptr != text.data() + text.size())
        throw Error("parameter " + name + ": '" + std::string(text) + "' is not an integer");
    out = v;
}

void paramParse(std::string_view text, const std::string& name, bool& out) {
    if (text == "true" || text == "1" || text == "on" || text == "yes") out = true;
    else if (text == "false" || text == "0" || text == "off" || text == "no") out = false;
    else throw Error("parameter " + name + ": '" + std::string(text) + "' is not true or false");
}

void paramParse(std::string_view text, const std::string&, std::string& out) { out = std::string(text); }

const ParamSet::Entry& ParamSet::find(std::string_view name) const {
    for (size_t i = 0; i < infos_.size(); ++i)
        if (infos_[i].name == name) return entries_[i];
    throw Error("unknown parameter '" + std::string(name) + "' (`heft params` lists them all)");
}

void ParamSet::set(std::string_view name, std::string_view value) { find(name).set(value); }

void ParamSet::setAssignment(std::string_view assignment) {
    auto eq = assignment.find('=');
    if (eq == std::string_view::npos || eq == 0)
        throw Error("--set expects name=value, got '" + std::string(assignment) + "'");
    set(assignment.substr(0, eq), assignment.substr(eq + 1));
}

std::string ParamSet::get(std::string_view name) const { return find(name).get(); }

}  // namespace heft
