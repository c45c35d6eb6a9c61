#include <gtest/gtest.h>

#include "geometry/contact.hpp"

using namespace ihi;
using namespace ihi::geometry;

namespace {
channel_edges unit_square_channel() {
    return channel_edges({polygon_with_holes{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {}}});
}
}  // namespace

TEST(Contact, SegmentCrossingTheChannelEdge) {
    // Segment from inside (0.5, 0.5) to outside (1.5, 0.5): the outer half (length 0.5) is in
    // intact ice; penetration 0 at the crossing, 0.25 at the piece middle, 0.5 at the end.
    const auto ch = unit_square_channel();
    std::vector<contact_piece> out;
    clip_segment(ch, {0.5, 0.5}, {1.5, 0.5}, 1e-6, 10.0, out);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_NEAR(out[0].t0, 0.5, 1e-12);
    EXPECT_NEAR(out[0].t1, 1.0, 1e-12);
    EXPECT_NEAR(out[0].d0, 0.0, 1e-12);
    EXPECT_NEAR(out[0].dm, 0.25, 1e-12);
    EXPECT_NEAR(out[0].d1, 0.5, 1e-12);
}

TEST(Contact, SegmentOnTheBoundaryIsNotInContact) {
    // A segment lying exactly on the channel edge (the parallel midbody in a straight run).
    const auto ch = unit_square_channel();
    std::vector<contact_piece> out;
    clip_segment(ch, {0.2, 1.0}, {0.8, 1.0}, 1e-6, 10.0, out);
    EXPECT_TRUE(out.empty());
    // Just outside by less than the tolerance: still not in contact.
    clip_segment(ch, {0.2, 1.0 + 1e-7}, {0.8, 1.0 + 1e-7}, 1e-6, 10.0, out);
    EXPECT_TRUE(out.empty());
    // Outside by more than the tolerance: in contact over its whole length.
    clip_segment(ch, {0.2, 1.0 + 1e-5}, {0.8, 1.0 + 1e-5}, 1e-6, 10.0, out);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_NEAR(out[0].t1 - out[0].t0, 1.0, 1e-12);
}

TEST(Contact, SegmentThroughAVertexSplitsInTwoPieces) {
    // From (-0.5, 0.5) to (1.5, 0.5) through the square: two outer pieces of 0.5 each.
    const auto ch = unit_square_channel();
    std::vector<contact_piece> out;
    clip_segment(ch, {-0.5, 0.5}, {1.5, 0.5}, 1e-6, 10.0, out);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_NEAR(out[0].t1 - out[0].t0, 0.25, 1e-12);
    EXPECT_NEAR(out[1].t1 - out[1].t0, 0.25, 1e-12);
    // Through a corner exactly: (-1, -1) -> (2, 2) touches (0,0) and (1,1).
    out.clear();
    clip_segment(ch, {-1, -1}, {2, 2}, 1e-6, 10.0, out);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_NEAR((out[0].t1 - out[0].t0) + (out[1].t1 - out[1].t0), 2.0 / 3.0, 1e-12);
}

TEST(Contact, ChannelWidthAcrossTheTrack) {
    const channel_edges ch({polygon_with_holes{{{0, -0.4}, {10, -0.4}, {10, 0.4}, {0, 0.4}}, {}}});
    EXPECT_NEAR(channel_width_at(ch, {5, 0.1}, {0, 1}), 0.8, 1e-12);
    EXPECT_EQ(channel_width_at(ch, {5, 2.0}, {0, 1}), 0.0);
}
