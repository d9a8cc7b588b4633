#pragma once
// What pair_style polygon/shadow keeps of a neighbour pair from one step to the next: the narrow
// phase's state (cached separating axis, reference edge) and the tangential springs of the pair's
// points, in one 64-byte record per pair of the neighbour list, updated in place.
//
// Why not ContactHistory (double-buffered CSR, as pair_style clump uses): a polygon pair has at
// most 2 points except in a deep-overlap fallback (at most 4), so two springs fit in the record
// beside the state, and the pair loop reads and rewrites one cache line per pair instead of
// pushing back into a buffer and keeping begin/count arrays. Springs beyond the second go to an
// overflow list (double-buffered: rare, so a linear search by pair is fine).
//
// Lifetime, as with ContactHistory: the springs of a pair are those written by the last compute;
// a pair visited without penetrating points writes none (clear_springs), and its springs die. At a
// neighbour rebuild the records follow the pairs through the list's previous_index (remap).
#include "contact/ContactHistory.h"
#include "geometry/ShadowOverlap.h"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace granula {

class PolygonPairHistory {
public:
    static constexpr int inline_springs = 2;
    static constexpr int max_springs = 4; ///< collide() returns at most 4 points

    struct alignas(64) Record {
        ShadowState shadow;
        std::uint8_t springs = 0; ///< springs written by the last compute (inline + overflow)
        std::uint32_t feature[inline_springs] = {0, 0};
        double xi[inline_springs] = {0.0, 0.0};
        Vec2 body_point[inline_springs];
    };
    static_assert(sizeof(Record) == 64, "one cache line per neighbour pair");

    std::size_t pairs() const { return records_.size(); }
    Record& operator[](std::size_t pair) { return records_[pair]; }
    const Record& operator[](std::size_t pair) const { return records_[pair]; }

    /// Fresh records (no state, no springs) when the pair count changed without a remap.
    void resize(std::size_t pairs) {
        if (records_.size() == pairs) return;
        records_.assign(pairs, Record{});
        overflow_.clear();
        overflow_previous_.clear();
        size_ = 0;
    }

    /// After a neighbour rebuild: new pair s was old pair map[s] (-1: new pair).
    void remap(const std::vector<int>& map) {
        std::vector<Record> records(map.size());
        std::vector<OverflowSpring> overflow;
        std::size_t size = 0;
        for (std::size_t s = 0; s < map.size(); ++s) {
            const int old = map[s];
            if (old < 0 || static_cast<std::size_t>(old) >= records_.size()) continue;
            records[s] = records_[old];
            size += records[s].springs;
            if (records[s].springs > inline_springs)
                for (const OverflowSpring& o : overflow_)
                    if (o.pair == static_cast<std::size_t>(old)) overflow.push_back({s, o.spring});
        }
        records_.swap(records);
        overflow_.swap(overflow);
        overflow_previous_.clear();
        size_ = size;
    }

    /// Starts a step that rewrites the springs of every pair (in place for the inline ones).
    void begin_step() {
        overflow_previous_.swap(overflow_);
        overflow_.clear();
        size_ = 0;
    }

    /// Last step's springs of `pair`, in point order (valid until the pair is written this step).
    int previous(std::size_t pair, Spring out[max_springs]) const {
        return gather(pair, overflow_previous_, out);
    }
    /// The springs written by the last compute, in point order.
    int current(std::size_t pair, Spring out[max_springs]) const {
        return gather(pair, overflow_, out);
    }

    /// The pair writes no spring this step.
    static void clear_springs(Record& r) { r.springs = 0; }
    /// Writes the next spring of `pair` this step (after clear_springs, all springs of a pair
    /// consecutively, in point order).
    /// Inlined by force: it runs for every contact point, its overflow branch almost never.
    [[gnu::always_inline]] void append(std::size_t pair, Record& r, const Spring& s) {
        if (r.springs < inline_springs) {
            r.feature[r.springs] = s.feature;
            r.xi[r.springs] = s.xi;
            r.body_point[r.springs] = s.body_point;
        } else {
            append_overflow(pair, s);
        }
        ++r.springs;
        ++size_;
    }

    /// The common case of append, for a pair whose springs this step all fit in the record:
    /// spring `rank` (< inline_springs, in point order, after clear_springs), then end_inline
    /// with their count. The same record as append gives, without a count to test per spring.
    [[gnu::always_inline]] static void set_inline(Record& r, int rank, std::uint32_t feature,
                                                  double xi, Vec2 body_point) {
        r.feature[rank] = feature;
        r.xi[rank] = xi;
        r.body_point[rank] = body_point;
    }
    void end_inline(Record& r, int count) {
        r.springs = static_cast<std::uint8_t>(count);
        size_ += static_cast<std::size_t>(count);
    }

    /// Drops every spring, keeps the narrow phase's state (friction switched off).
    void drop_springs() {
        for (Record& r : records_) r.springs = 0;
        overflow_.clear();
        overflow_previous_.clear();
        size_ = 0;
    }
    void clear() { *this = PolygonPairHistory{}; }
    /// Springs written by the last compute.
    std::size_t size() const { return size_; }

private:
    struct OverflowSpring {
        std::size_t pair = 0;
        Spring spring;
    };

    [[gnu::noinline]] void append_overflow(std::size_t pair, const Spring& s) {
        overflow_.push_back({pair, s});
    }

    int gather(std::size_t pair, const std::vector<OverflowSpring>& overflow,
               Spring out[max_springs]) const {
        const Record& r = records_[pair];
        int count = 0;
        for (; count < r.springs && count < inline_springs; ++count)
            out[count] = Spring{r.feature[count], r.xi[count], r.body_point[count]};
        if (r.springs > inline_springs)
            for (const OverflowSpring& o : overflow)
                if (o.pair == pair && count < max_springs) out[count++] = o.spring;
        return count;
    }

    std::vector<Record> records_;
    std::vector<OverflowSpring> overflow_, overflow_previous_;
    std::size_t size_ = 0;
};

/// The grain-wall springs of pair_style polygon/shadow, slot = 4 * grain + side, with the part of
/// ContactHistory's interface the style uses. A step clears only the slots the step before last
/// wrote (the grains at the walls, a few hundred), not 2 x 4N counters: every counter is zero but
/// those of the slots in `written`, which lists them.
class WallSpringHistory {
public:
    /// Starts a step with `slots` slots: last step's springs become the previous ones (none
    /// survive a change of the slot count).
    void begin_step(std::size_t slots) {
        prev_.swap(cur_);
        prev_begin_.swap(cur_begin_);
        prev_count_.swap(cur_count_);
        prev_written_.swap(cur_written_);
        if (prev_count_.size() != slots) {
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
    std::span<const Spring> previous(std::size_t slot) const {
        if (prev_count_[slot] == 0) return {};
        return {prev_.data() + prev_begin_[slot], prev_count_[slot]};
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
    void clear() { *this = WallSpringHistory{}; }
    std::size_t size() const { return cur_.size(); }

    // Restart support: the springs written last step, and their slots (a slot's begin means
    // nothing when its count is 0).
    const std::vector<Spring>& current() const { return cur_; }
    const std::vector<std::uint32_t>& current_begin() const { return cur_begin_; }
    const std::vector<std::uint32_t>& current_count() const { return cur_count_; }
    void set_current(std::vector<Spring> springs, std::vector<std::uint32_t> begin,
                     std::vector<std::uint32_t> count) {
        cur_ = std::move(springs);
        cur_begin_ = std::move(begin);
        cur_count_ = std::move(count);
        cur_written_.clear();
        for (std::size_t slot = 0; slot < cur_count_.size(); ++slot)
            if (cur_count_[slot] > 0) cur_written_.push_back(static_cast<std::uint32_t>(slot));
    }

private:
    std::vector<Spring> prev_, cur_;
    std::vector<std::uint32_t> prev_begin_, prev_count_, cur_begin_, cur_count_;
    std::vector<std::uint32_t> prev_written_, cur_written_; ///< slots with a count, per buffer
};

} // namespace granula
