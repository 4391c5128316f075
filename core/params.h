#pragma once
// The parameter registry. Each stage declares its parameters once, as an X-macro list
// X(type, name, default, limits, unit, description); the macro makes the stage's Params struct
// (so the default lives in one place), the registry entries that the CLI (--set name=value,
// `heft params`) and the GUI's settings panel are generated from, and the limit checks of the
// stage's validate(). Limits are a range (atLeast, above, inRange, ...) or a list of choices
// (oneOf("a|b")); rules between parameters stay in validate(), which the registry runs on
// every change, so a value is refused when it is set, never later when a stage is built.
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace heft {

// Expands one X-macro entry into a struct field with its default.
#define HEFT_PARAM_FIELD(type, name, def, limits, unit, desc) type name = def;
// Expands one X-macro entry into a registry entry; needs `set`, `prefix` and `params` in scope.
#define HEFT_PARAM_BIND(type, name, def, limits, unit, desc) \
    set.add<type>(prefix + #name, &params.name, type(def), limits, unit, desc);
// Expands one X-macro entry into its limit check (in validate(); needs `prefix` in scope).
#define HEFT_PARAM_CHECK(type, name, def, limits, unit, desc) ::heft::checkParam(prefix + #name, name, limits);

// What values a parameter accepts: a closed or open range for numbers, a list for text.
struct ParamLimits {
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
    bool minExclusive = false, maxExclusive = false;
    bool zeroAllowed = false;  // 0 means "off" although it lies outside the range
    std::vector<std::string> choices;  // text parameters: the allowed values (empty: any text)

    bool bounded() const { return min > -std::numeric_limits<double>::infinity() || max < std::numeric_limits<double>::infinity(); }
    bool allows(double v) const;
    bool allows(const std::string& v) const;
    // "at least 1", "in (0, 1]", "0 or at least 64", "one of paper, improved" ("" when unlimited).
    std::string describe() const;
};

ParamLimits noLimit();
ParamLimits atLeast(double min);
ParamLimits above(double min);
ParamLimits inRange(double min, double max);
ParamLimits aboveUpTo(double min, double max);
ParamLimits zeroOrAtLeast(double min);
ParamLimits zeroOrInRange(double min, double max);
ParamLimits oneOf(const char* choicesSeparatedByBars);

// Throws heft::Error "NAME must be LIMITS, got VALUE" when the value lies outside its limits.
void checkParam(const std::string& name, double value, const ParamLimits& limits);
void checkParam(const std::string& name, int value, const ParamLimits& limits);
void checkParam(const std::string& name, bool value, const ParamLimits& limits);
void checkParam(const std::string& name, const std::string& value, const ParamLimits& limits);

struct ParamInfo {
    std::string name;
    std::string type;
    std::string unit;
    std::string description;
    std::string defaultValue;
    ParamLimits limits;
};

class ParamSet {
public:
    template <class T>
    void add(std::string name, T* field, T defaultValue, ParamLimits limits, const char* unit, const char* description);
    // The rules between the parameters of one group ("stereo."), run after each change in it and
    // by validateAll(); they throw heft::Error.
    void addGroupRule(std::string prefix, std::function<void()> validate);

    // Parses, checks the limits and the group's rules; on any failure the old value is put back
    // and heft::Error names the parameter and what is wrong. Renamed parameters are found under
    // their old names too (with the new name in the error, when there is one).
    void set(std::string_view name, std::string_view value);
    // Parses "name=value".
    void setAssignment(std::string_view assignment);
    // Several "name=value" at once (a command line's --set): rules between parameters are checked
    // after all of them, so their order does not matter; all or nothing.
    void setAssignments(const std::vector<std::string>& assignments);
    std::string get(std::string_view name) const;
    bool has(std::string_view name) const;
    const std::vector<ParamInfo>& list() const { return infos_; }
    const ParamInfo& info(std::string_view name) const;
    // Every group's rules and every value's limits (a struct changed directly, settings restored).
    void validateAll() const;
    // An old name that now means `to` (kept so that stored sessions and settings still load).
    void addRename(std::string from, std::string to);
    // The current name of `name` (itself, or what it was renamed to).
    std::string currentName(std::string_view name) const;

    // Every value as one JSON object {"name": "value", ...} (what a session stores).
    std::string valuesJson() const;
    // Sets every value of such an object; unknown names and bad values are errors naming `what`
    // (a file, a session) and the parameter; nothing is changed then.
    void setFromJson(std::string_view json, const std::string& what);

private:
    struct Entry {
        std::function<void(std::string_view)> set;  // parses, checks the limits, assigns
        std::function<void(std::string_view)> restore;  // puts back a value get() gave (no checks)
        std::function<std::string()> get;
        std::function<void()> check;  // the current value against the limits
    };
    // Applies (name, value) pairs, then the rules of the groups they touched; all or nothing.
    void setBatch(const std::vector<std::pair<std::string, std::string>>& values, const std::string& what);
    size_t indexOf(std::string_view name) const;  // throws for an unknown name
    std::vector<ParamInfo> infos_;
    std::vector<Entry> entries_;
    std::vector<std::pair<std::string, std::function<void()>>> rules_;
    std::vector<std::pair<std::string, std::string>> renames_;
};

std::string paramToString(double v);
std::string paramToString(int v);
std::string paramToString(bool v);
std::string paramToString(const std::string& v);
void paramParse(std::string_view text, const std::string& name, double& out);
void paramParse(std::string_view text, const std::string& name, int& out);
void paramParse(std::string_view text, const std::string& name, bool& out);
void paramParse(std::string_view text, const std::string& name, std::string& out);
const char* paramTypeName(double);
const char* paramTypeName(int);
const char* paramTypeName(bool);
const char* paramTypeName(const std::string&);

template <class T>
void ParamSet::add(std::string name, T* field, T defaultValue, ParamLimits limits, const char* unit,
                   const char* description) {
    infos_.push_back({name, paramTypeName(defaultValue), unit, description, paramToString(defaultValue), limits});
    entries_.push_back({[field, name, limits](std::string_view v) {
                            T parsed{};
                            paramParse(v, name, parsed);
                            checkParam(name, parsed, limits);
                            *field = parsed;
                        },
                        [field, name](std::string_view v) { paramParse(v, name, *field); },
                        [field] { return paramToString(*field); },
                        [field, name, limits] { checkParam(name, *field, limits); }});
}

}  // namespace heft
