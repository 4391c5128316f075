#include "core/params.h"

#include "core/error.h"
#include "core/io/json_strict.h"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <optional>

namespace heft {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<std::string> splitBars(const char* text) {
    std::vector<std::string> out;
    std::string s(text);
    for (size_t start = 0;;) {
        size_t bar = s.find('|', start);
        out.push_back(s.substr(start, bar - start));
        if (bar == std::string::npos) break;
        start = bar + 1;
    }
    return out;
}
}  // namespace

bool ParamLimits::allows(double v) const {
    if (zeroAllowed && v == 0) return true;
    if (minExclusive ? !(v > min) : !(v >= min)) return false;
    if (maxExclusive ? !(v < max) : !(v <= max)) return false;
    return true;
}

bool ParamLimits::allows(const std::string& v) const {
    if (choices.empty()) return true;
    for (const auto& c : choices)
        if (c == v) return true;
    return false;
}

namespace {
// A bound as a person writes it: 100000, not the shortest round-trip text 1e+05.
std::string boundText(double v) {
    if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(int64_t(v));
    return paramToString(v);
}
}  // namespace

std::string ParamLimits::describe() const {
    if (!choices.empty()) {
        std::string s = "one of ";
        for (size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
        return s;
    }
    if (!bounded()) return "";
    std::string s = zeroAllowed ? "0 or " : "";
    if (max == kInf) return s + (minExclusive ? "above " : "at least ") + boundText(min);
    if (min == -kInf) return s + (maxExclusive ? "below " : "at most ") + boundText(max);
    return s + "in " + (minExclusive ? "(" : "[") + boundText(min) + ", " + boundText(max) +
           (maxExclusive ? ")" : "]");
}

ParamLimits noLimit() { return {}; }
ParamLimits atLeast(double min) { return {min, kInf, false, false, false, {}}; }
ParamLimits above(double min) { return {min, kInf, true, false, false, {}}; }
ParamLimits inRange(double min, double max) { return {min, max, false, false, false, {}}; }
ParamLimits aboveUpTo(double min, double max) { return {min, max, true, false, false, {}}; }
ParamLimits zeroOrAtLeast(double min) { return {min, kInf, false, false, true, {}}; }
ParamLimits zeroOrInRange(double min, double max) { return {min, max, false, false, true, {}}; }
ParamLimits oneOf(const char* choices) { return {-kInf, kInf, false, false, false, splitBars(choices)}; }

void checkParam(const std::string& name, double value, const ParamLimits& limits) {
    if (!limits.allows(value)) throw Error(name + " must be " + limits.describe() + ", got " + paramToString(value));
}
void checkParam(const std::string& name, int value, const ParamLimits& limits) { checkParam(name, double(value), limits); }
void checkParam(const std::string&, bool, const ParamLimits&) {}
void checkParam(const std::string& name, const std::string& value, const ParamLimits& limits) {
    if (!limits.allows(value)) throw Error(name + " must be " + limits.describe() + ", got '" + value + "'");
}

std::string paramToString(double v) {
    // The shortest text that reads back as the same double: a stored session replays exactly.
    char buf[64];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return ec == std::errc() ? std::string(buf, end) : std::to_string(v);
}
std::string paramToString(int v) { return std::to_string(v); }
std::string paramToString(bool v) { return v ? "true" : "false"; }
std::string paramToString(const std::string& v) { return v; }

const char* paramTypeName(double) { return "real"; }
const char* paramTypeName(int) { return "integer"; }
const char* paramTypeName(bool) { return "bool"; }
const char* paramTypeName(const std::string&) { return "text"; }

void paramParse(std::string_view text, const std::string& name, double& out) {
    // Decimal only (from_chars, not strtod): "0x10" is not 16, "inf" and "nan" are not numbers,
    // and the locale cannot change what a stored session's text means.
    std::string_view digits = text.size() > 1 && text[0] == '+' ? text.substr(1) : text;
    double v = 0;
    auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v, std::chars_format::general);
    if (digits.empty() || ec != std::errc() || ptr != digits.data() + digits.size() || !std::isfinite(v))
        throw Error("parameter " + name + ": '" + std::string(text) + "' is not a finite decimal number");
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

void ParamSet::addGroupRule(std::string prefix, std::function<void()> validate) {
    rules_.emplace_back(std::move(prefix), std::move(validate));
}

void ParamSet::addRename(std::string from, std::string to) { renames_.emplace_back(std::move(from), std::move(to)); }

std::string ParamSet::currentName(std::string_view name) const {
    for (const auto& [from, to] : renames_)
        if (from == name) return to;
    return std::string(name);
}

size_t ParamSet::indexOf(std::string_view asked) const {
    std::string name = currentName(asked);
    for (size_t i = 0; i < infos_.size(); ++i)
        if (infos_[i].name == name) return i;
    throw Error("unknown parameter '" + std::string(asked) + "' (`heft params` lists them all)");
}

bool ParamSet::has(std::string_view name) const {
    std::string n = currentName(name);
    for (const auto& i : infos_)
        if (i.name == n) return true;
    return false;
}

const ParamInfo& ParamSet::info(std::string_view name) const { return infos_[indexOf(name)]; }

namespace {
std::pair<std::string, std::string> splitAssignment(std::string_view assignment) {
    auto eq = assignment.find('=');
    if (eq == std::string_view::npos || eq == 0)
        throw Error("--set expects name=value, got '" + std::string(assignment) + "'");
    return {std::string(assignment.substr(0, eq)), std::string(assignment.substr(eq + 1))};
}
}  // namespace

void ParamSet::setBatch(const std::vector<std::pair<std::string, std::string>>& values, const std::string& what) {
    std::vector<std::pair<size_t, std::string>> before;  // what each touched entry held
    try {
        std::vector<std::pair<size_t, std::string>> namedAs;  // which name set each entry
        for (const auto& [name, value] : values) {
            size_t i = indexOf(name);
            // An old name and its new one in one set: which one was meant is not for Heft to guess.
            for (const auto& [j, asked] : namedAs)
                if (j == i && asked != name)
                    throw Error("both '" + asked + "' and '" + name + "' are given, and they are the same parameter " +
                                infos_[i].name + " (one was renamed): keep one");
            namedAs.emplace_back(i, name);
            before.emplace_back(i, entries_[i].get());
            entries_[i].set(value);
        }
        for (const auto& [prefix, rule] : rules_)
            for (const auto& b : before)
                if (infos_[b.first].name.compare(0, prefix.size(), prefix) == 0) {
                    rule();
                    break;
                }
    } catch (const Error& e) {
        // Put the touched values back, last change first, so a name given twice ends as it began.
        for (auto it = before.rbegin(); it != before.rend(); ++it) entries_[it->first].restore(it->second);
        throw Error(what.empty() ? std::string(e.what()) : what + ": " + e.what());
    }
}

void ParamSet::set(std::string_view name, std::string_view value) {
    setBatch({{std::string(name), std::string(value)}}, "");
}

void ParamSet::setAssignment(std::string_view assignment) {
    setBatch({splitAssignment(assignment)}, "");
}

void ParamSet::setAssignments(const std::vector<std::string>& assignments) {
    std::vector<std::pair<std::string, std::string>> values;
    for (const auto& a : assignments) values.push_back(splitAssignment(a));
    setBatch(values, "");
}

std::string ParamSet::get(std::string_view name) const { return entries_[indexOf(name)].get(); }

void ParamSet::validateAll() const {
    for (const auto& e : entries_) e.check();
    for (const auto& [prefix, rule] : rules_) rule();
}

std::string ParamSet::valuesJson() const {
    nlohmann::json j = nlohmann::json::object();
    for (size_t i = 0; i < infos_.size(); ++i) j[infos_[i].name] = entries_[i].get();
    return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void ParamSet::setFromJson(std::string_view text, const std::string& what) {
    std::optional<nlohmann::json> parsed = parseJsonStrict(text, what);
    if (!parsed || !parsed->is_object()) throw Error(what + ": the parameters are not a JSON object of name: value");
    const nlohmann::json& j = *parsed;
    std::vector<std::pair<std::string, std::string>> values;
    for (const auto& [name, value] : j.items())
        values.emplace_back(name, value.is_string() ? value.get<std::string>() : value.dump());
    setBatch(values, what);
}

}  // namespace heft
