#pragma once
// Tangential springs per contact point, grouped by "slot" (a neighbour pair, or a grain-wall
// pair). Double-buffered: each step writes the springs of the points that are in contact, in slot
// order, reading last step's springs of the same slot by feature id. A point not in contact this
// step loses its spring (it is simply not written). At a neighbour rebuild, slots are renumbered
// with the list's previous_index so that springs survive.
#include "core/Vec2.h"

#include <cstdint>
#include <span>
#include <vector>

namespace granula {

struct Spring {
    std::uint32_t feature = 0; ///< which point of the pair (member pair, feature pair)
    double xi = 0.0;           ///< tangential spring elongation along t [m]
    Vec2 body_point;           ///< contact point in i's body frame (polygon fallback matching)
};

/// A step clears only the slots that the buffer it reuses had written (listed as it wrote them),
/// not every slot's counters: most slots have no spring (e.g. 4 x grains wall slots, of which a
/// few hundred touch a wall), and clearing 2 x slots counters each step cost more than the springs.
class ContactHistory {
public:
    /// Starts a step with `slots` slots: last step's springs become the previous ones.
    void begin_step(std::size_t slots) {
        prev_.swap(cur_);
        prev_begin_.swap(cur_begin_);
        prev_count_.swap(cur_count_);
        prev_written_.swap(cur_written_);
        if (prev_count_.size() != slots) { // slot count changed without a remap: nothing survives
            prev_.clear();
            prev_begin_.assign(slots, 0);
            prev_count_.assign(slots, 0);
            prev_written_.clear();
        }
        if (cur_count_.size() != slots) {
            cur_begin_.assign(slots, 0);
            cur_count_.assign(slots, 0);
        } else {
            for (std::uint32_t slot : cur_written_) cur_count_[slot] = 0;
        }
        cur_written_.clear();
        cur_.clear();
    }
    /// Renumbers last step's slots after a neighbour rebuild (new slot s was old slot map[s]).
    void remap_current(const std::vector<int>& map) {
        std::vector<std::uint32_t> begin(map.size(), 0), count(map.size(), 0);
        for (std::size_t s = 0; s < map.size(); ++s)
            if (map[s] >= 0 && static_cast<std::size_t>(map[s]) < cur_begin_.size()) {
                begin[s] = cur_begin_[map[s]];
                count[s] = cur_count_[map[s]];
            }
        cur_begin_.swap(begin);
        cur_count_.swap(count);
        list_written();
    }
    /// Last step's springs of `slot` (a slot's begin means nothing when its count is 0).
    std::span<const Spring> previous(std::size_t slot) const {
        if (prev_count_[slot] == 0) return {};
        return {prev_.data() + prev_begin_[slot], prev_count_[slot]};
    }
    /// Previous spring of `feature` in `slot`, 0 when it is new.
    double previous_xi(std::size_t slot, std::uint32_t feature) const {
        const std::uint32_t b = prev_begin_[slot], e = b + prev_count_[slot];
        for (std::uint32_t k = b; k < e; ++k)
            if (prev_[k].feature == feature) return prev_[k].xi;
        return 0.0;
    }
    /// Writes a spring of `slot`; all springs of a slot must be written consecutively.
    void store(std::size_t slot, const Spring& s) {
        if (cur_count_[slot] == 0) {
            cur_begin_[slot] = static_cast<std::uint32_t>(cur_.size());
            cur_written_.push_back(static_cast<std::uint32_t>(slot));
        }
        cur_.push_back(s);
        ++cur_count_[slot];
    }
    void clear() { *this = ContactHistory{}; }
    std::size_t size() const { return cur_.size(); }

    // Restart support: the springs written last step, and their slots.
    const std::vector<Spring>& current() const { return cur_; }
    const std::vector<std::uint32_t>& current_begin() const { return cur_begin_; }
    const std::vector<std::uint32_t>& current_count() const { return cur_count_; }
    void set_current(std::vector<Spring> springs, std::vector<std::uint32_t> begin,
                     std::vector<std::uint32_t> count) {
        cur_ = std::move(springs);
        cur_begin_ = std::move(begin);
        cur_count_ = std::move(count);
        list_written();
    }

private:
    void list_written() {
        cur_written_.clear();
        for (std::size_t slot = 0; slot < cur_count_.size(); ++slot)
            if (cur_count_[slot] > 0) cur_written_.push_back(static_cast<std::uint32_t>(slot));
    }

    std::vector<Spring> prev_, cur_;
    std::vector<std::uint32_t> prev_begin_, prev_count_, cur_begin_, cur_count_;
    std::vector<std::uint32_t> prev_written_, cur_written_; ///< slots with a count, per buffer
};

} // namespace granula
