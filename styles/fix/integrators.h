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
    std::vector<int> rows_; ///< grains of the group
    std::uint32_t bit_ = 1;
};

} // namespace granula
