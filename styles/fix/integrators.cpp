#include "styles/fix/integrators.h"

#include "run/Simulation.h"

namespace granula {

IntegratorFix::IntegratorFix(Simulation& sim, const std::string& id, const std::string& group,
                             const Args& args, const char* style)
    : Fix(sim, id, group) {
    if (!args.empty())
        throw InputError(std::string("Illegal fix ") + style + " command: unexpected '" + args[0] +
                         "'");
    bit_ = sim.groups.bit(group);
}

void IntegratorFix::init() {
    rows_.clear();
    const auto& mask = sim_.grains.mask;
    for (std::size_t i = 0; i < mask.size(); ++i)
        if (mask[i] & bit_) rows_.push_back(static_cast<int>(i));
    all_rows_ = rows_.size() == mask.size();
}

} // namespace granula
