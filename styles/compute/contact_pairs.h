#pragma once
// Shared by the contact computes (coordination, contacts, orientation, stress): the contact
// table's points grouped by NEIGHBOUR CONTACT, i.e. by pair of bodies (two grains, or a grain and
// a wall), and the study's classification of a pair of grains by its points
// (doc/model/observables.md; Szarf et al. 2011, Fig. 3):
//   polygons  CE: corner-edge (one point)             EE: edge-edge (two points)
//   clumps    (i) one point (one disc pair)           (ii) two points involving three discs
//             (iii) two points involving four discs   (iv) three points or more
//   groups    CE = (i) + (ii), EE = (iii) + (iv);  simple SC = one point, complex CC = several.
// A clump point's feature is a * M + b with a, b the member indices in grains i and j and
// M = max(1, shapes.max_features()) (styles/pair/clump.cpp), so the discs a pair involves are
// the distinct a plus the distinct b of its points.
#include "contact/ContactTable.h"
#include "core/Error.h"
#include "grains/Grains.h"
#include "grains/Shapes.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace granula {

/// Which points of the table count as contacts.
enum class PointSelection : std::uint8_t {
    compressive, ///< fn > 0 only (force-bearing points; the default everywhere)
    all,         ///< every recorded point (overlap h > 0, even if damping cancelled fn)
};

/// The study's classes of a neighbour contact between two grains.
enum class PairClass : std::uint8_t { i = 0, ii, iii, iv, polygon_ce, polygon_ee };

struct NeighbourContact {
    int i = 0;      ///< grain row
    int j = 0;      ///< grain row, or -1 - side for a wall
    int first = 0;  ///< its points are rows order[first .. first + points) of the table
    int points = 0; ///< selected points of this pair
    PairClass kind = PairClass::i;
    bool with_wall() const { return j < 0; }
    /// The study's CE group: polygon CE, clump (i) and (ii).
    bool ce_group() const {
        return kind == PairClass::i || kind == PairClass::ii || kind == PairClass::polygon_ce;
    }
    bool simple() const { return points == 1; }
};

/// Throws unless the table holds the contacts of `step` (LAMMPS: "Compute used in variable
/// between runs is not current"): the pair style writes it only during runs that asked for it.
inline void require_current(const ContactTable& table, long long step, const std::string& style,
                            const std::string& id) {
    if (table.step != step)
        throw InputError(
            "Compute " + style + " '" + id + "' reads the contact table, which holds " +
            (table.step < 0 ? std::string("no step") : "step " + std::to_string(table.step)) +
            ", not the current step " + std::to_string(step) +
            ": evaluate it during a run, or after a run that had this compute (run 0 will do)");
}

class NeighbourContacts {
public:
    /// Groups the selected points of `table` whose grains are all in `groupbit` (a wall is in
    /// every group). Wall contacts are kept only when `walls` is true. Pairs come out sorted by
    /// (i, j) rows, their points in table order: deterministic whatever the pair style's order.
    void build(const ContactTable& table, const Grains& grains, const Shapes& shapes,
               std::uint32_t groupbit, PointSelection selection, bool walls) {
        const auto& pts = table.points;
        order.clear();
        pairs.clear();
        auto in_group = [&](int row) { return row < 0 || (grains.mask[row] & groupbit) != 0; };
        for (std::size_t k = 0; k < pts.size(); ++k) {
            const ContactPoint& p = pts[k];
            if (selection == PointSelection::compressive && !(p.fn > 0.0)) continue;
            if (p.with_wall() && !walls) continue;
            if (!in_group(p.i) || !in_group(p.j)) continue;
            order.push_back(static_cast<int>(k));
        }
        auto key = [&](int k) {
            const ContactPoint& p = pts[k];
            if (p.j < 0) return std::pair<int, int>{p.i, p.j};
            return std::pair<int, int>{std::min(p.i, p.j), std::max(p.i, p.j)};
        };
        std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
        const std::uint32_t m = static_cast<std::uint32_t>(std::max(1, shapes.max_features()));
        for (std::size_t s = 0; s < order.size();) {
            const auto k0 = key(order[s]);
            std::size_t e = s + 1;
            while (e < order.size() && key(order[e]) == k0) ++e;
            NeighbourContact c;
            c.i = k0.first;
            c.j = k0.second;
            c.first = static_cast<int>(s);
            c.points = static_cast<int>(e - s);
            c.kind = classify(pts, s, e, m);
            pairs.push_back(c);
            s = e;
        }
    }

    /// The table rows of a pair's points.
    const int* rows(const NeighbourContact& c) const { return order.data() + c.first; }

    std::vector<int> order;
    std::vector<NeighbourContact> pairs;

private:
    PairClass classify(const std::vector<ContactPoint>& pts, std::size_t s, std::size_t e,
                       std::uint32_t m) {
        bool polygon = false, edge_edge = false;
        for (std::size_t k = s; k < e; ++k) {
            const ContactType t = pts[order[k]].type;
            polygon = polygon || t != ContactType::disc;
            edge_edge = edge_edge || t == ContactType::edge_edge;
        }
        if (polygon) return edge_edge ? PairClass::polygon_ee : PairClass::polygon_ce;
        const std::size_t n = e - s;
        if (n == 1) return PairClass::i;
        if (n >= 3) return PairClass::iv;
        // Two points: count the distinct member discs of each grain they involve.
        const std::uint32_t f0 = pts[order[s]].feature, f1 = pts[order[s + 1]].feature;
        const int discs = (f0 / m == f1 / m ? 1 : 2) + (f0 % m == f1 % m ? 1 : 2);
        return discs >= 4 ? PairClass::iii : PairClass::ii;
    }
};

} // namespace granula
