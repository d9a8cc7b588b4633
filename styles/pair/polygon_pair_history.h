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
        set_inline_count(r, count);
        add_written(static_cast<std::size_t>(count));
    }
    /// end_inline in two parts, for a loop that keeps its count of springs written in a register
    /// (the record's count is a byte, whose store the compiler must assume changes any member):
    /// the record's count now, the sum once at the end.
    static void set_inline_count(Record& r, int count) {
        r.springs = static_cast<std::uint8_t>(count);
    }
    void add_written(std::size_t count) { size_ += count; }
    /// The records, in pair order (for a loop that keeps the base in a register).
    Record* data() { return records_.data(); }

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

} // namespace granula
