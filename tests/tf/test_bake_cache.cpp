// SPDX-License-Identifier: MIT
// Baking with a BakeCache (tf/bake.hpp): after an edit only the edited node and the
// ensemble above it are baked again, the table is bit-identical to an uncached bake, undo
// finds every table again, and the size, range map and reduction histograms are part of
// the key. The cache is bounded and can be cleared or moved.
#include <gtest/gtest.h>

#include <cstring>
#include <utility>

#include "document_fixtures.hpp"
#include "volsig/tf/bake.hpp"
#include "volsig/tf/document.hpp"

namespace volsig::tf {
namespace {

using test::axis;
using test::widget;

// Ensemble "e" over value × |∇f| of three widget TFs "w0", "w1", "w2".
Document three_members() {
  Document d;
  d.spaces = {{.id = "value", .axes = {axis(Quantity::value, 0, 1, 24)}},
              {.id = "vg", .axes = {axis(Quantity::value, 0, 1, 24), axis(Quantity::gradmag, 0, 2, 16)}}};
  d.tfs = {{.id = "w0", .space = "vg", .name = "", .body = WidgetSet{{widget(WidgetShape::triangle, 0.3, 0, 0.1, 1.5, {1, 0.5f, 0, 0.8f})}}},
           {.id = "w1", .space = "vg", .name = "", .body = WidgetSet{{widget(WidgetShape::ellipse, 0.6, 1, 0.2, 0.5, {0, 0.4f, 1, 0.6f})}}},
           {.id = "w2", .space = "vg", .name = "", .body = WidgetSet{{widget(WidgetShape::gaussian, 0.8, 0.5, 0.1, 0.3, {0.2f, 1, 0.2f, 0.9f})}}}};
  d.ensembles = {{.id = "e",
                  .space = "vg",
                  .name = "",
                  .members = {{.ref = "w0", .weight = 1, .op = Operator::add},
                              {.ref = "w1", .weight = 0.7, .op = Operator::max},
                              {.ref = "w2", .weight = 0.5, .op = Operator::add}}}};
  d.output = "e";
  return d;
}

bool bits_equal(const Table& a, const Table& b) {
  return a.axes == b.axes && a.rgba.size() == b.rgba.size() &&
         std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(Rgba)) == 0;
}

// Hits and misses of one bake.
struct Counts {
  std::size_t hits, misses;
  friend bool operator==(const Counts&, const Counts&) = default;
};
std::ostream& operator<<(std::ostream& os, const Counts& c) {
  return os << c.hits << " hits, " << c.misses << " misses";
}
Counts bake_counting(const Document& d, const BakeRequest& r, BakeCache& cache, Table& out) {
  const std::size_t h = cache.hits(), m = cache.misses();
  out = bake(d, r, &cache);
  return {cache.hits() - h, cache.misses() - m};
}

TEST(BakeCache, AnEditRebakesOnlyTheEditedMemberAndTheEnsemble) {
  Editor ed(three_members());
  BakeCache cache;
  Table t;
  EXPECT_EQ(bake_counting(ed.document(), {}, cache, t), (Counts{0, 4}));
  const Table before = bake(ed.document(), {});
  EXPECT_TRUE(bits_equal(t, before));
  EXPECT_EQ(cache.size(), 4u);

  ed.apply(patch::move_widget(ed.document(), "w1", 0, {0.55, 1.2, 0}), "move widget");
  EXPECT_EQ(bake_counting(ed.document(), {}, cache, t), (Counts{2, 2})) << "w0, w2 found; w1, e baked";
  const Table edited = bake(ed.document(), {});
  EXPECT_TRUE(bits_equal(t, edited));
  EXPECT_FALSE(bits_equal(edited, before)) << "the edit changed the table";

  ASSERT_TRUE(ed.undo());
  EXPECT_EQ(bake_counting(ed.document(), {}, cache, t), (Counts{1, 0})) << "the ensemble's table is found whole";
  EXPECT_TRUE(bits_equal(t, before));
  ASSERT_TRUE(ed.redo());
  EXPECT_EQ(bake_counting(ed.document(), {}, cache, t), (Counts{1, 0}));
  EXPECT_TRUE(bits_equal(t, edited));

  // A member baked on its own is the member's table inside the ensemble's bake.
  BakeRequest one;
  one.node = "w2";
  EXPECT_EQ(bake_counting(ed.document(), one, cache, t), (Counts{1, 0}));
  EXPECT_TRUE(bits_equal(t, bake(ed.document(), one)));
}

TEST(BakeCache, SizeAndRangeMapArePartOfTheKey) {
  Document d = three_members();
  BakeCache cache;
  Table t;
  bake_counting(d, {}, cache, t);
  BakeRequest smaller;
  smaller.size = {12, 8};
  EXPECT_EQ(bake_counting(d, smaller, cache, t), (Counts{0, 4}));
  EXPECT_TRUE(bits_equal(t, bake(d, smaller)));
  d.range_map = RangeMap{.kind = RangeMap::Kind::piecewise, .points = {{0, 0}, {0.5, 0.2}, {1, 1}}};
  EXPECT_EQ(bake_counting(d, {}, cache, t), (Counts{0, 4})) << "the map warps every coordinate";
  EXPECT_TRUE(bits_equal(t, bake(d, {})));
  BakeRequest raw;
  raw.apply_range_map = false;
  EXPECT_EQ(bake_counting(d, raw, cache, t), (Counts{1, 0})) << "unwarped: the first bake's table";
  EXPECT_TRUE(bits_equal(t, bake(d, raw)));
}

// A 2D member reduced into a 1D ensemble: its own table does not depend on the counts, the
// ensemble's does.
TEST(BakeCache, ReductionHistogramsArePartOfTheEnsemblesKey) {
  Document d = three_members();
  d.tfs.push_back({.id = "c", .space = "value", .name = "",
                   .body = Curve1D{.colour = {{.x = 0, .r = 1, .g = 0, .b = 0}, {.x = 1, .r = 0, .g = 0, .b = 1}},
                                   .opacity = {{.x = 0, .a = 0.2f}, {.x = 1, .a = 0.4f}}}});
  d.ensembles.push_back({.id = "r", .space = "value", .name = "",
                         .members = {{.ref = "c", .weight = 1, .op = Operator::add},
                                     {.ref = "w1", .weight = 1, .op = Operator::max}}});
  d.output = "r";
  validate(d);
  hist::Histogram h;
  h.axes = {hist::Axis{.quantity = Quantity::value, .bins = 24, .min = 0, .max = 1},
            hist::Axis{.quantity = Quantity::gradmag, .bins = 16, .min = 0, .max = 2}};
  h.counts.assign(24 * 16, 0);
  for (std::size_t i = 0; i < h.counts.size(); ++i) h.counts[i] = (i * 7) % 5;
  BakeRequest r;
  r.histograms = {{"vg", h}};
  BakeCache cache;
  Table t;
  EXPECT_EQ(bake_counting(d, r, cache, t), (Counts{0, 3}));
  EXPECT_TRUE(bits_equal(t, bake(d, r)));
  EXPECT_EQ(bake_counting(d, r, cache, t), (Counts{1, 0}));
  r.histograms["vg"].counts[24 * 8 + 14] += 100;  // value bin 14 now weighs |∇f| ≈ 1.06
  EXPECT_EQ(bake_counting(d, r, cache, t), (Counts{2, 1})) << "c and w1 found, r baked";
  const Table changed = bake(d, r);
  EXPECT_TRUE(bits_equal(t, changed));
}

TEST(BakeCache, TimelineKeysAreFoundAtAnyTime) {
  Document d = three_members();
  d.timeline = Timeline{.space = "vg",
                        .keys = {{.time = 0, .ref = "w0", .range_map = {}}, {.time = 1, .ref = "e", .range_map = {}}},
                        .curves = {TransitionCurve{}}};
  d.output = kTimelineId;
  validate(d);
  BakeCache cache;
  Table t;
  BakeRequest r;
  r.time = 0.5;
  EXPECT_EQ(bake_counting(d, r, cache, t), (Counts{1, 4})) << "w0 baked, then found inside e";
  EXPECT_TRUE(bits_equal(t, bake(d, r)));
  r.time = 0.25;  // the keys' tables are the same; only the blend differs
  EXPECT_EQ(bake_counting(d, r, cache, t), (Counts{2, 0}));
  EXPECT_TRUE(bits_equal(t, bake(d, r)));
}

TEST(BakeCache, IsBoundedClearedAndMoved) {
  Editor ed(three_members());
  BakeCache small(2);
  EXPECT_EQ(small.capacity(), 2u);
  Table t;
  bake_counting(ed.document(), {}, small, t);
  EXPECT_EQ(small.size(), 2u) << "the least recently used dropped";
  // e was stored last: still there.
  EXPECT_EQ(bake_counting(ed.document(), {}, small, t), (Counts{1, 0}));
  ed.apply(patch::move_widget(ed.document(), "w1", 0, {0.5, 1, 0}));
  // Each table baked pushes out the least recently used, so w2 is gone by its turn too.
  EXPECT_EQ(bake_counting(ed.document(), {}, small, t), (Counts{0, 4}));
  EXPECT_EQ(small.size(), 2u);
  EXPECT_TRUE(bits_equal(t, bake(ed.document(), {})));

  small.clear();
  EXPECT_EQ(small.size(), 0u);
  EXPECT_EQ(small.hits(), 0u);
  EXPECT_EQ(small.misses(), 0u);

  BakeCache cache;
  bake_counting(ed.document(), {}, cache, t);
  BakeCache moved = std::move(cache);
  EXPECT_EQ(moved.size(), 4u);
  EXPECT_EQ(bake_counting(ed.document(), {}, moved, t), (Counts{1, 0}));
  EXPECT_EQ(cache.size(), 0u);  // moved from: holds nothing, caches nothing (tf/bake.hpp)
  EXPECT_TRUE(bits_equal(bake(ed.document(), {}, &cache), bake(ed.document(), {})));
  EXPECT_EQ(cache.hits() + cache.misses(), 0u);
  EXPECT_TRUE(bits_equal(bake(ed.document(), {}, nullptr), bake(ed.document(), {})));
}

}  // namespace
}  // namespace volsig::tf
