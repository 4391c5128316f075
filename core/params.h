#pragma once
// The parameter registry. Each stage declares its parameters once, as an X-macro list
// X(type, name, default, unit, description); the macro makes both the stage's Params struct
// (so the default lives in one place) and the registry entries that the CLI (--set name=value,
// `heft params`) and later the GUI settings panel are generated from.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace heft {

// Expands one X-macro entry into a struct field with its default.
#define HEFT_PARAM_FIELD(type, name, def, unit, desc) type name = def;
// Expands one X-macro entry into a registry entry; needs `set`, `prefix` and `params` in scope.
#define HEFT_PARAM_BIND(type, name, def, unit, desc) \
    set.add<type>(prefix + #name, &params.name, type(def), unit, desc);

struct ParamInfo {
    std::string name;
    std::string type;
    std::string unit;
    std::string description;
    std::string defaultValue;
};

class ParamSet {
public:
    template <class T>
    void add(std::string name, T* field, T defaultValue, const char* unit, const char* description);

    // Throws heft::Error naming the parameter when it is unknown or the value does not parse.
    void set(std::string_view name, std::string_view value);
    // Parses "name=value".
    void setAssignment(std::string_view assignment);
    std::string get(std::string_view name) const;
    const std::vector<ParamInfo>& list() const { return infos_; }

private:
    struct Entry {
        std::function<void(std::string_view)> set;
        std::function<std::string()> get;
    };
    const Entry& find(std::string_view name) const;
    std::vector<ParamInfo> infos_;
    std::vector<Entry> entries_;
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
void ParamSet::add(std::string name, T* field, T defaultValue, const char* unit, const char* description) {
    infos_.push_back({name, paramTypeName(defaultValue), unit, description, paramToString(defaultValue)});
    entries_.push_back({[field, name](std::string_view v) { paramParse(v, name, *field); },
                        [field] { return paramToString(*field); }});
}

}  // namespace heft
