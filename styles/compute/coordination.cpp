// compute coordination: z* with rattlers removed iteratively (definition in coordination.h).
#include "styles/compute/coordination.h"

#include "run/Simulation.h"

namespace granula {

CoordinationCompute::CoordinationCompute(Simulation& sim, const std::string& id,
                                         const std::string& group, const Args& args)
    : Compute(sim, id, group), bit_(sim.groups.bit(group)) {
    for (std::size_t k = 0; k < args.size(); k += 2) {
        const std::string& w = args[k];
        if (w != "walls" && w != "points")
            unknown_keyword(w, "compute coordination", "walls points");
        if (k + 1 >= args.size())
            throw InputError("compute coordination: missing value after '" + w + "'");
        const std::string& v = args[k + 1];
        if (w == "walls")
            walls_ = parse_bool(v, "compute coordination walls");
        else if (v == "compressive")
            selection_ = PointSelection::compressive;
        else if (v == "all")
            selection_ = PointSelection::all;
        else
            throw InputError("compute coordination: unknown points '" + v +
                             "'. Valid choices are: compressive all");
    }
}

void CoordinationCompute::init() {
    bit_ = sim_.groups.bit(group_);
    computed_ = -1;
}

void CoordinationCompute::update() {
    if (computed_ == sim_.serial) return;
    require_current(sim_.contacts, sim_.step, "coordination", id_);
    computed_ = sim_.serial;
    const Grains& g = sim_.grains;
    const int n = static_cast<int>(g.count());
    pairs_.build(sim_.contacts, g, sim_.shapes, bit_, selection_, walls_);

    count0_.assign(n, 0);
    adj_first_.assign(n + 1, 0);
    for (const auto& c : pairs_.pairs) {
        ++count0_[c.i];
        if (c.with_wall()) continue;
        ++count0_[c.j];
        ++adj_first_[c.i + 1];
        ++adj_first_[c.j + 1];
    }
    for (int i = 0; i < n; ++i) adj_first_[i + 1] += adj_first_[i];
    adj_.resize(adj_first_[n]);
    {
        std::vector<int>& fill = queue_; // reused as the fill cursor
        fill.assign(adj_first_.begin(), adj_first_.end() - 1);
        for (const auto& c : pairs_.pairs) {
            if (c.with_wall()) continue;
            adj_[fill[c.i]++] = c.j;
            adj_[fill[c.j]++] = c.i;
        }
    }

    // Iterative removal: a grain with fewer than two compressive neighbours is a rattler; its
    // neighbours lose that contact, which may make them rattlers in turn.
    count_ = count0_;
    rattler_.assign(n, 0);
    queue_.clear();
    for (int i = 0; i < n; ++i)
        if ((g.mask[i] & bit_) && count_[i] < 2) {
            rattler_[i] = 1;
            queue_.push_back(i);
        }
    for (std::size_t q = 0; q < queue_.size(); ++q) {
        const int r = queue_[q];
        for (int k = adj_first_[r]; k < adj_first_[r + 1]; ++k) {
            const int h = adj_[k];
            if (rattler_[h]) continue;
            if (--count_[h] < 2) {
                rattler_[h] = 1;
                queue_.push_back(h);
            }
        }
        count_[r] = 0;
    }

    long long members = 0, backbone = 0, sum0 = 0, sum = 0, backbone_pairs = 0, points = 0;
    for (int i = 0; i < n; ++i) {
        if (!(g.mask[i] & bit_)) continue;
        ++members;
        sum0 += count0_[i];
        if (rattler_[i]) continue;
        ++backbone;
        sum += count_[i];
    }
    for (const auto& c : pairs_.pairs) {
        if (rattler_[c.i]) continue;
        if (c.with_wall()) {
            ++backbone_pairs;
            points += c.points;
        } else if (!rattler_[c.j]) {
            ++backbone_pairs;
            points += 2 * c.points;
        }
    }
    const double nb = static_cast<double>(backbone), nm = static_cast<double>(members);
    result_.assign(6, 0.0);
    result_[0] = backbone ? static_cast<double>(sum) / nb : 0.0;
    result_[1] = members ? static_cast<double>(sum0) / nm : 0.0;
    result_[2] = members ? static_cast<double>(members - backbone) / nm : 0.0;
    result_[3] = backbone ? static_cast<double>(points) / nb : 0.0;
    result_[4] = nb;
    result_[5] = static_cast<double>(backbone_pairs);
}

const std::vector<std::uint8_t>& CoordinationCompute::rattler_flags() {
    update();
    return rattler_;
}

const std::vector<int>& CoordinationCompute::neighbour_counts() {
    update();
    return count0_;
}

const std::vector<int>& CoordinationCompute::backbone_counts() {
    update();
    return count_;
}

double CoordinationCompute::compute_scalar() {
    update();
    return result_[0];
}

void CoordinationCompute::compute_vector(std::vector<double>& out) {
    update();
    out = result_;
}

} // namespace granula

GRANULA_COMPUTE("coordination", granula::CoordinationCompute);
