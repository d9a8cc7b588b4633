#pragma once
// Named groups of grains as bits of Grains::mask (LAMMPS's groupbit). Group "all" is bit 0.
#include "core/Error.h"

#include <cstdint>
#include <string>
#include <vector>

namespace granula {

class Groups {
public:
    Groups() { names_.push_back("all"); }
    /// Bit of an existing group, or InputError naming the group.
    std::uint32_t bit(const std::string& name) const {
        for (std::size_t k = 0; k < names_.size(); ++k)
            if (names_[k] == name) return 1u << k;
        throw InputError("Could not find group ID '" + name + "'");
    }
    bool has(const std::string& name) const {
        for (const auto& n : names_)
            if (n == name) return true;
        return false;
    }
    /// Bit of a group, created when new (at most 32 groups, as in LAMMPS).
    std::uint32_t find_or_create(const std::string& name) {
        if (has(name)) return bit(name);
        for (std::size_t k = 0; k < names_.size(); ++k)
            if (names_[k].empty()) {
                names_[k] = name;
                return 1u << k;
            }
        if (names_.size() >= 32) throw InputError("Too many groups (32 at most)");
        names_.push_back(name);
        return 1u << (names_.size() - 1);
    }
    void remove(const std::string& name) {
        if (name == "all") throw InputError("Cannot delete group 'all'");
        for (auto& n : names_)
            if (n == name) n.clear();
    }
    const std::vector<std::string>& names() const { return names_; }

private:
    std::vector<std::string> names_;
};

} // namespace granula
