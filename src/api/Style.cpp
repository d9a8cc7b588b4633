#include "api/Style.h"

#include "run/Simulation.h"

namespace granula {

void Fix::modify(const Args& args) {
    throw InputError("fix_modify: fix '" + id_ + "' has no keyword '" +
                     (args.empty() ? std::string() : args[0]) + "'");
}

void Compute::modify(const Args& args) {
    throw InputError("compute_modify: compute '" + id_ + "' has no keyword '" +
                     (args.empty() ? std::string() : args[0]) + "'");
}

void Dump::modify(const Args& args) {
    throw InputError("dump_modify: dump '" + id_ + "' has no keyword '" +
                     (args.empty() ? std::string() : args[0]) + "'");
}

double Compute::scalar() {
    if (scalar_step_ != sim_.serial) {
        scalar_ = compute_scalar();
        scalar_step_ = sim_.serial;
    }
    return scalar_;
}

const std::vector<double>& Compute::vector_values() {
    if (vector_step_ != sim_.serial) {
        vector_.assign(vector_size(), 0.0);
        compute_vector(vector_);
        vector_step_ = sim_.serial;
    }
    return vector_;
}

double Compute::vector(std::size_t i) {
    const auto& v = vector_values();
    if (i < 1 || i > v.size())
        throw InputError("Compute '" + id_ + "' vector index " + std::to_string(i) +
                         " is out of range (1-" + std::to_string(v.size()) + ")");
    return v[i - 1];
}

} // namespace granula
