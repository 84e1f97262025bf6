// SPDX-License-Identifier: MIT
// 1D TFs (METHODS.md §7) at hand-computed points, steps and ends; space and quantity
// names; tables: entry centres, multilinear lookup, clamping and size limits; baking a 1D
// curve at its entry centres.
#include <gtest/gtest.h>

#include <random>

#include "model_fixtures.hpp"
#include "volsig/error.hpp"
#include "volsig/tf.hpp"

namespace volsig::tf {
namespace {

using namespace fixtures;

TEST(Curve1D, InterpolatesColourAndOpacityIndependently) {
  Curve1D c{.colour = {{0, 0, 0, 0}, {1, 1, 0.5f, 0}},
            .opacity = {{0.2, 0}, {0.6, 1}}};
  expect_near(c.at(0.5), {0.5f, 0.25f, 0, 0.75f}, 1e-6, "inside both");
  expect_near(c.at(0.1), {0.1f, 0.05f, 0, 0}, 1e-6, "before the first opacity point");
  expect_near(c.at(0.6), {0.6f, 0.3f, 0, 1}, 1e-6, "on the last opacity point");
  expect_near(c.at(0.8), {0.8f, 0.4f, 0, 1}, 1e-6, "after the last opacity point");
}

TEST(Curve1D, ConstantBeyondTheEnds) {
  Curve1D c{.colour = {{2, 0.2f, 0.4f, 0.6f}, {3, 1, 1, 1}}, .opacity = {{2, 0.3f}, {3, 0.9f}}};
  expect_near(c.at(-100), {0.2f, 0.4f, 0.6f, 0.3f}, 0, "left");
  expect_near(c.at(2), {0.2f, 0.4f, 0.6f, 0.3f}, 0, "first point");
  expect_near(c.at(3), {1, 1, 1, 0.9f}, 0, "last point");
  expect_near(c.at(1e9), {1, 1, 1, 0.9f}, 0, "right");
}

TEST(Curve1D, StepTakesTheLaterPointAtTheStep) {
  Curve1D c{.colour = {{0, 1, 0, 0}, {0.5, 1, 0, 0}, {0.5, 0, 0, 1}, {1, 0, 0, 1}},
            .opacity = {{0, 0}, {0.5, 0}, {0.5, 1}, {1, 1}}};
  expect_near(c.at(0.25), {1, 0, 0, 0}, 0, "below the step");
  expect_near(c.at(0.4999), {1, 0, 0, 0}, 0, "just below the step");
  expect_near(c.at(0.5), {0, 0, 1, 1}, 0, "at the step");
  expect_near(c.at(0.75), {0, 0, 1, 1}, 0, "above the step");
}

TEST(Curve1D, EmptyListsGiveZero) {
  EXPECT_EQ(Curve1D{}.at(0.3), Rgba{});
  Curve1D only_opacity{.colour = {}, .opacity = {{0, 0.5f}}};
  EXPECT_EQ(only_opacity.at(7), (Rgba{0, 0, 0, 0.5f}));
}

TEST(Space, NamesAndKinds) {
  for (const Quantity q : {Quantity::value, Quantity::gradmag, Quantity::d2, Quantity::cov})
    EXPECT_EQ(parse_quantity(quantity_name(q)), q);
  EXPECT_STREQ(quantity_name(Quantity::gradmag), "gradmag");
  EXPECT_FALSE(parse_quantity("gradient"));
  EXPECT_EQ(parse_space_kind("value-gradmag-d2"),
            (std::vector<Quantity>{Quantity::value, Quantity::gradmag, Quantity::d2}));
  EXPECT_EQ(parse_space_kind("value-cov"), (std::vector<Quantity>{Quantity::value, Quantity::cov}));
  EXPECT_FALSE(parse_space_kind("gradmag-value"));  // value comes first
  EXPECT_FALSE(parse_space_kind("value-cov-d2"));
  EXPECT_FALSE(parse_space_kind("value-"));
  const Space s = space("s", {axis(Quantity::value, 0, 1, 8), axis(Quantity::d2, -1, 1, 8)});
  EXPECT_EQ(s.kind(), "value-d2");
  EXPECT_EQ(s.dims(), 2);
}

TEST(Table, LookupAtCentresMidpointsAndBeyond) {
  Table t = make_table({axis(Quantity::value, 0, 4, 4)});  // centres 0.5 1.5 2.5 3.5
  for (int i = 0; i < 4; ++i) t.at(i) = Rgba{0.1f * i, 0.2f, 1 - 0.2f * i, 0.25f * i};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(t.lookup(0.5 + i), t.at(i)) << i;
  expect_near(t.lookup(2.0), {0.15f, 0.2f, 0.7f, 0.375f}, 1e-6, "midpoint of entries 1 and 2");
  expect_near(t.lookup(0.75), {0.025f, 0.2f, 0.95f, 0.0625f}, 1e-6, "quarter of 0..1");
  EXPECT_EQ(t.lookup(0.2), t.at(0));   // before the first centre
  EXPECT_EQ(t.lookup(-50), t.at(0));
  EXPECT_EQ(t.lookup(3.9), t.at(3));   // after the last centre
  EXPECT_EQ(t.lookup(1e6), t.at(3));
}

TEST(Table, BilinearIn2D) {
  Table t = make_table({axis(Quantity::value, 0, 2, 2), axis(Quantity::gradmag, 0, 2, 2)});
  t.at(0, 0) = {0, 0, 0, 0};
  t.at(1, 0) = {1, 0, 0, 0.4f};
  t.at(0, 1) = {0, 1, 0, 0.8f};
  t.at(1, 1) = {1, 1, 1, 1};
  expect_near(t.lookup(1, 1), {0.5f, 0.5f, 0.25f, 0.55f}, 1e-6, "centre of the four");
  // (0.75, 1.25): weight 0.25 towards x = 1, 0.75 towards y = 1, so
  // a = .75·.25·0 + .25·.25·.4 + .75·.75·.8 + .25·.75·1.
  expect_near(t.lookup(0.75, 1.25), {0.25f, 0.75f, 0.1875f, 0.025f + 0.45f + 0.1875f}, 1e-6,
              "(0.75, 1.25)");
}

TEST(Table, TrilinearReproducesLinearFunctions) {
  // Multilinear interpolation is exact for a function linear in each coordinate.
  const auto f = [](double x, double y, double z) { return 0.1 * x + 0.05 * y + 0.02 * z; };
  Table t = make_table({axis(Quantity::value, -1, 3, 5), axis(Quantity::gradmag, 0, 2, 3),
                        axis(Quantity::d2, -2, 2, 4)});
  const auto centre = [&](int a, int i) {
    return t.axes[a].min + (i + 0.5) * (t.axes[a].max - t.axes[a].min) / t.axes[a].bins;
  };
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 5; ++i)
        t.at(i, j, k).a = static_cast<float>(f(centre(0, i), centre(1, j), centre(2, k)));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int n = 0; n < 50; ++n) {
    // Inside the first and last centres on every axis.
    const double x = centre(0, 0) + u(rng) * (centre(0, 4) - centre(0, 0));
    const double y = centre(1, 0) + u(rng) * (centre(1, 2) - centre(1, 0));
    const double z = centre(2, 0) + u(rng) * (centre(2, 3) - centre(2, 0));
    EXPECT_NEAR(t.lookup(x, y, z).a, f(x, y, z), 1e-6);
  }
}

TEST(Table, SizeLimitsCheckedBeforeAllocating) {
  const auto expect_size_error = [](std::vector<SpaceAxis> axes) {
    try {
      make_table(std::move(axes));
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "size");
    }
  };
  expect_size_error({axis(Quantity::value, 0, 1, 0)});
  expect_size_error({axis(Quantity::value, 0, 1, -3)});
  expect_size_error({axis(Quantity::value, 0, 1, 4097)});
  expect_size_error({});
  // 1024³ = 2^30 entries (16 GiB): rejected as a size error (field "size") before any
  // allocation, which would otherwise fail with std::bad_alloc or take the machine's memory.
  expect_size_error({axis(Quantity::value, 0, 1, 1024), axis(Quantity::gradmag, 0, 1, 1024),
                     axis(Quantity::d2, 0, 1, 1024)});
  expect_size_error({axis(Quantity::value, 0, 1, 4096), axis(Quantity::gradmag, 0, 1, 4096),
                     axis(Quantity::d2, 0, 1, 4096)});
  EXPECT_EQ(make_table({axis(Quantity::value, 0, 1, 4096)}).rgba.size(), 4096u);
  EXPECT_NO_THROW(make_table({axis(Quantity::value, 0, 1, 16), axis(Quantity::gradmag, 0, 1, 16)}));
}

TEST(Bake, CurveAtEntryCentres) {
  Document d;
  d.spaces.push_back(space("v", {axis(Quantity::value, 0, 10, 5)}));
  d.tfs.push_back(tf("t", "v", ramp(0, {0, 0, 1, 0}, 10, {1, 0, 0, 1})));
  d.output = "t";
  // Centres 1, 3, 5, 7, 9 of the space's 5 bins.
  BakeRequest r;
  const Table t = bake(d, r);
  ASSERT_EQ(t.rgba.size(), 5u);
  EXPECT_EQ(t.axes, d.spaces[0].axes);
  for (int i = 0; i < 5; ++i) {
    const float v = 0.1f + 0.2f * i;
    expect_near(t.at(i), {v, 0, 1 - v, v}, 1e-6, "entry " + std::to_string(i));
  }
  // 2 entries: centres 2.5 and 7.5.
  r.size = {2};
  const Table t2 = bake(d, r);
  expect_near(t2.at(0), {0.25f, 0, 0.75f, 0.25f}, 1e-6, "2 entries, first");
  expect_near(t2.at(1), {0.75f, 0, 0.25f, 0.75f}, 1e-6, "2 entries, second");
}

TEST(Bake, BadRequestsAreErrors) {
  Document d = doc_ab();
  BakeRequest r;
  EXPECT_THROW(bake(d, r), Error);  // no output and no node
  r.node = "nope";
  EXPECT_THROW(bake(d, r), Error);
  r.node = "a";
  r.size = {4, 4};  // the space is 1D
  EXPECT_THROW(bake(d, r), Error);
  r.size = {0};
  EXPECT_THROW(bake(d, r), Error);
  d.tfs[0].space = "missing";
  r.size = {};
  EXPECT_THROW(bake(d, r), Error);
}

}  // namespace
}  // namespace volsig::tf
