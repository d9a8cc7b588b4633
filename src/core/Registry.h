#pragma once
// Name -> factory registries. Each style registers itself from its own .cpp with one of the
// GRANULA_* macros below; nothing central lists styles. The map lives in a function-local static,
// so registration works whatever the order of static initialisation.
#include "core/Error.h"

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace granula {

template <class Factory> class Registry {
public:
    struct Entry {
        Factory make;
        std::string file; ///< source file that registered it (for the registration test)
    };

    static Registry& instance() {
        static Registry registry;
        return registry;
    }

    bool add(const std::string& name, Factory make, const char* file) {
        entries_[name] = Entry{std::move(make), file};
        return true;
    }

    bool has(const std::string& name) const { return entries_.count(name) != 0; }

    /// The factory for `name`, or an InputError listing the valid names.
    const Factory& get(const std::string& name, const std::string& kind) const {
        auto it = entries_.find(name);
        if (it == entries_.end())
            throw InputError("Unknown " + kind + " '" + name + "'. Valid " + kind +
                             "s are: " + joined_names());
        return it->second.make;
    }

    std::vector<std::string> names() const {
        std::vector<std::string> out;
        for (const auto& [name, entry] : entries_) out.push_back(name);
        return out;
    }
    const std::map<std::string, Entry>& entries() const { return entries_; }

    std::string joined_names() const {
        std::string s;
        for (const auto& [name, entry] : entries_) s += (s.empty() ? "" : " ") + name;
        return s;
    }

private:
    Registry() = default;
    std::map<std::string, Entry> entries_;
};

} // namespace granula

#define GRANULA_CONCAT_(a, b) a##b
#define GRANULA_CONCAT(a, b) GRANULA_CONCAT_(a, b)
