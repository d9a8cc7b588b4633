#pragma once
// Shared by the time-integration fixes: the group's rows, refreshed at init.
#include "api/Style.h"

#include <vector>

namespace granula {

class Simulation;

/// Base of the integrators: selects the grains of the group once per run.
class IntegratorFix : public Fix {
public:
    IntegratorFix(Simulation& sim, const std::string& id, const std::string& group,
                  const Args& args, const char* style);
    void init() override;
    bool integrates() const override { return true; }

protected:
    /// Calls f(i) for every grain of the group: a plain counted loop when the group is every
    /// grain (the usual case), so the compiler can vectorise the update.
    template <class F> void for_each_row(F&& f) const {
        if (all_rows_) {
            const int n = static_cast<int>(rows_.size());
            for (int i = 0; i < n; ++i) f(i);
        } else {
            for (int i : rows_) f(i);
        }
    }

    std::vector<int> rows_; ///< grains of the group
    bool all_rows_ = false; ///< rows_ is 0, 1, ..., n-1
    std::uint32_t bit_ = 1;
};

} // namespace granula
