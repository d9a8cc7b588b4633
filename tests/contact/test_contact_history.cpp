// ContactHistory (src/contact/ContactHistory.h): the double-buffered springs of pair_style clump
// and of polygon/shadow's walls. A step clears only the slots its reused buffer had written, so
// the lifetime rules must hold exactly as if every counter were cleared: a spring lives one
// step, a slot not written comes back empty, a slot count change drops everything, restored and
// remapped springs are last step's and are cleared in their turn.
#include "contact/ContactHistory.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

using namespace granula;

namespace {

Spring spring(std::uint32_t feature, double xi) {
    return Spring{feature, xi, {}};
}

} // namespace

TEST(ContactHistory, ASpringLivesOneStepAndASlotNotWrittenComesBackEmpty) {
    ContactHistory h;
    h.begin_step(8);
    h.store(3, spring(1, 0.1));
    h.store(3, spring(2, 0.2));
    h.store(6, spring(3, 0.3));
    EXPECT_EQ(h.size(), 3u);

    h.begin_step(8);
    ASSERT_EQ(h.previous(3).size(), 2u);
    EXPECT_EQ(h.previous(3)[1].xi, 0.2);
    ASSERT_EQ(h.previous(6).size(), 1u);
    EXPECT_EQ(h.previous(0).size(), 0u);
    h.store(5, spring(4, 0.4)); // slot 3 and 6 not written this step: their springs die

    // The buffer written two steps ago is reused: its slots must come back cleared.
    h.begin_step(8);
    EXPECT_EQ(h.previous(3).size(), 0u);
    EXPECT_EQ(h.previous(6).size(), 0u);
    ASSERT_EQ(h.previous(5).size(), 1u);
    EXPECT_EQ(h.previous(5)[0].xi, 0.4);
    EXPECT_EQ(h.size(), 0u);
    for (std::size_t slot = 0; slot < 8; ++slot)
        EXPECT_EQ(h.current_count()[slot], 0u) << "slot " << slot;
    h.store(3, spring(5, 0.5));
    h.begin_step(8);
    ASSERT_EQ(h.previous(3).size(), 1u);
    EXPECT_EQ(h.previous(3)[0].xi, 0.5);
    EXPECT_EQ(h.previous(5).size(), 0u);
}

TEST(ContactHistory, ASlotCountChangeDropsEverythingAndRestoredSpringsAreLastStepsAfterBegin) {
    ContactHistory h;
    h.begin_step(8);
    h.store(2, spring(1, 0.1));
    h.begin_step(12); // grains added: nothing survives
    EXPECT_EQ(h.previous(2).size(), 0u);
    h.store(9, spring(2, 0.2));

    // A restart: springs set as the current ones, then a step begins.
    h.clear();
    h.set_current({spring(7, 0.7), spring(8, 0.8)}, {0, 0, 0, 0, 0, 0, 0, 0},
                  {0, 0, 0, 0, 2, 0, 0, 0});
    h.begin_step(8);
    ASSERT_EQ(h.previous(4).size(), 2u);
    EXPECT_EQ(h.previous(4)[1].xi, 0.8);
    h.store(1, spring(9, 0.9));
    h.begin_step(8);
    EXPECT_EQ(h.previous(4).size(), 0u); // the restored slot, cleared when its buffer came back
    ASSERT_EQ(h.previous(1).size(), 1u);
    h.begin_step(8);
    for (std::size_t slot = 0; slot < 8; ++slot)
        EXPECT_EQ(h.previous(slot).size(), 0u) << "slot " << slot;
}

TEST(ContactHistory, RemappedSpringsFollowTheirSlotsAndAreClearedInTheirTurn) {
    ContactHistory h;
    h.begin_step(6);
    h.store(1, spring(1, 0.1));
    h.store(4, spring(2, 0.2));
    h.remap_current({4, -1, 1, -1, -1}); // a rebuild: new slot 0 was 4, new slot 2 was 1
    h.begin_step(5);
    ASSERT_EQ(h.previous(0).size(), 1u);
    EXPECT_EQ(h.previous(0)[0].xi, 0.2);
    ASSERT_EQ(h.previous(2).size(), 1u);
    EXPECT_EQ(h.previous(2)[0].xi, 0.1);
    EXPECT_EQ(h.previous(1).size(), 0u);
    EXPECT_EQ(h.previous(4).size(), 0u);
    h.store(3, spring(3, 0.3));
    h.begin_step(5); // the remapped buffer comes back: its slots 0 and 2 must be cleared
    h.begin_step(5);
    for (std::size_t slot = 0; slot < 5; ++slot)
        EXPECT_EQ(h.previous(slot).size(), 0u) << "slot " << slot;
}
