// SPDX-License-Identifier: MIT
// Histograms from the session's cache equal the batch pipeline's (stats::compute_histogram),
// bin for bin, for every kind, on grids, meshes and series; after evictions under a small
// budget too; and an estimator change is computed in the background with progress.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "session_fixtures.hpp"
#include "support/histogram_checks.hpp"
#include "volsig/error.hpp"
#include "volsig/smoothing.hpp"

namespace volsig {
namespace {

void expect_same(const hist::Histogram& a, const hist::Histogram& b, const std::string& what) {
  SCOPED_TRACE(what);
  test::expect_same_histogram(a, b);
  EXPECT_GT(a.samples, 0u);
}

stats::HistogramRequest request(Quantity x, std::optional<Quantity> y, std::optional<Quantity> z = {}) {
  stats::HistogramRequest r;
  r.x = x;
  r.y = y;
  r.z = z;
  r.bins_x = 64;
  r.bins_y = 48;
  r.bins_z = 16;
  return r;
}

std::vector<std::pair<std::string, stats::HistogramRequest>> static_kinds() {
  std::vector<std::pair<std::string, stats::HistogramRequest>> k;
  k.emplace_back("value", request(Quantity::value, std::nullopt));
  k.emplace_back("value x gradmag", request(Quantity::value, Quantity::gradmag));
  k.emplace_back("value x d2", request(Quantity::value, Quantity::d2));
  k.emplace_back("volume", request(Quantity::value, Quantity::gradmag, Quantity::d2));
  k.emplace_back("gradmag", request(Quantity::gradmag, std::nullopt));
  auto outlier = request(Quantity::value, Quantity::gradmag);
  outlier.estimator.outlier_sigmas = 2.0;
  k.emplace_back("outlier filter", outlier);
  auto smoothed = request(Quantity::value, Quantity::gradmag);
  smoothed.estimator.smooth_levels = 1;
  k.emplace_back("smoothed", smoothed);
  auto percentile = request(Quantity::value, Quantity::gradmag);
  percentile.range_y = hist::parse_range("p1:p99", "y");
  k.emplace_back("percentile range", percentile);
  return k;
}

TEST(SessionHistograms, EqualThePipelineOnAGrid) {
  const Dataset data = test::small_sphere_grid();
  auto session = Session::open(data);
  for (const auto& [what, r] : static_kinds()) {
    expect_same(session->histogram(r).histogram, stats::compute_histogram(data, r).histogram, what);
    // Asked again, from the cache now (∇f cached: the array path instead of the fused one).
    expect_same(session->histogram(r).histogram, stats::compute_histogram(data, r).histogram, what + " (cached)");
  }
  EXPECT_GT(session->memory_report().hits, 0u);
}

TEST(SessionHistograms, EqualThePipelineOnAMesh) {
  const Dataset data = test::small_sphere_mesh();
  auto session = Session::open(data);
  for (auto [what, r] : static_kinds()) {
    expect_same(session->histogram(r).histogram, stats::compute_histogram(data, r).histogram, what);
    r.estimator.neighbourhood = deriv::NeighbourhoodKind::ring1;
    expect_same(session->histogram(r).histogram, stats::compute_histogram(data, r).histogram, what + ", ring1");
  }
}

TEST(SessionHistograms, EqualThePipelineOnASeries) {
  const Dataset data = test::small_series();
  auto session = Session::open(data);
  std::vector<std::pair<std::string, stats::HistogramRequest>> kinds;
  kinds.emplace_back("cov", request(Quantity::cov, std::nullopt));
  kinds.emplace_back("value x cov", request(Quantity::value, Quantity::cov));
  kinds.emplace_back("time histogram", request(Quantity::value, Quantity::time));
  auto step2 = request(Quantity::value, Quantity::gradmag);
  step2.time_step = 2;
  kinds.emplace_back("step 2", step2);
  auto pooled = request(Quantity::value, Quantity::gradmag);
  pooled.all_steps = true;
  kinds.emplace_back("all steps", pooled);
  for (const auto& [what, r] : kinds)
    expect_same(session->histogram(r).histogram, stats::compute_histogram(data, r).histogram, what);
}

TEST(SessionHistograms, EvictionUnderASmallBudgetGivesTheColdHistograms) {
  const Dataset data = test::small_sphere_grid(20);
  // Room for one ∇f entry (4 arrays of 20³ floats) and a little more, not for two.
  const std::uint64_t one_gradient = 4 * data.sample_count() * sizeof(float);
  auto session = Session::open(data, {.memory_budget = one_gradient + one_gradient / 2});
  const deriv::Gradient estimators[] = {deriv::Gradient::prewitt, deriv::Gradient::central,
                                        deriv::Gradient::sobel, deriv::Gradient::ls26};
  for (int round = 0; round < 2; ++round)
    for (deriv::Gradient g : estimators) {
      auto r = request(Quantity::value, Quantity::gradmag);
      r.estimator.gradient = g;
      r.estimator.outlier_sigmas = 3.0;  // needs the |∇f| array: cached
      expect_same(session->histogram(r).histogram, stats::compute_histogram(data, r).histogram,
                  std::string(deriv::gradient_name(g)));
      const MemoryReport m = session->memory_report();
      EXPECT_LE(m.used, m.budget);
    }
  EXPECT_GE(session->memory_report().evictions, 4u);
}

TEST(SessionHistograms, AJobReportsProgressAndCanBeCancelled) {
  auto session = Session::open(test::small_sphere_grid(32));
  auto r = request(Quantity::value, Quantity::d2);
  auto job = session->histogram_job(r);
  const auto& result = job->get();
  EXPECT_TRUE(job->ready());
  EXPECT_EQ(job->progress().fraction, 1.0);
  EXPECT_EQ(result.histogram.samples, session->dataset().sample_count());

  // A job cancelled while it waits in the queue never computes: with one job thread, the
  // second job waits behind the first (f'' by the Hessian path on 64³ nodes).
  auto one = Session::open(test::small_sphere_grid(64), {.job_threads = 1});
  auto first = one->histogram_job(request(Quantity::value, Quantity::d2));
  auto second = one->histogram_job(request(Quantity::value, Quantity::gradmag));
  second->cancel();
  EXPECT_GT(first->get().histogram.samples, 0u);
  EXPECT_THROW(second->get(), Cancelled);
}

// Smoothing runs level by level (so a cancel stops within a level): the result must be
// the library's all-levels-at-once smoothing, bit for bit.
TEST(SessionHistograms, SmoothingLevelByLevelEqualsTheLibrarysSmoothing) {
  const Dataset grid = test::small_sphere_grid(20);
  auto g = Session::open(grid, {.warm_up = false});
  stats::EstimatorOptions e;
  e.smooth_levels = 3;
  EXPECT_EQ(g->smoothed(0, e), deriv::smooth_grid(grid.grid(), grid.steps[0].values, {.levels = 3}));
  const Dataset mesh = test::small_sphere_mesh(800);
  auto m = Session::open(mesh, {.warm_up = false});
  EXPECT_EQ(m->smoothed(0, e), stats::smooth(mesh, 0, 3, e.k));
}

TEST(SessionHistograms, ACancelDuringSmoothingStopsWithinALevel) {
  auto session = Session::open(test::small_sphere_grid(64), {.warm_up = false});
  auto r = request(Quantity::value, Quantity::gradmag);
  r.estimator.smooth_levels = stats::kMaxSmoothLevels;  // 100 levels of 64³ nodes: a second or more
  auto job = session->histogram_job(r);
  while (!job->ready() && job->progress().stage != "smoothing") std::this_thread::sleep_for(std::chrono::milliseconds(1));
  job->cancel();
  EXPECT_THROW(job->get(), Cancelled);
  // Had the smoothing run through its levels before seeing the cancel, its result would be
  // in the cache now.
  EXPECT_EQ(session->memory_report().entries, 0u);
}

TEST(SessionHistograms, BadRequestsFailAtOnceWithTheFieldPath) {
  auto session = Session::open(test::small_sphere_grid(8));
  auto r = request(Quantity::value, Quantity::cov);  // not a series
  try {
    session->histogram_job(r);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.field().rfind("histogram/", 0), 0u) << e.what();
  }
  stats::EstimatorOptions bad;
  bad.gradient = deriv::Gradient::knn_wls;  // a mesh estimator on a grid
  try {
    session->set_estimator(bad);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "estimator/gradient");
  }
}

TEST(SessionHistograms, AnEstimatorChangeIsComputedInTheBackground) {
  const Dataset data = test::small_sphere_grid(24);
  auto session = Session::open(data);
  std::vector<Change::Kind> heard;
  session->subscribe([&](const Change& c) { heard.push_back(c.kind); });
  stats::EstimatorOptions e;
  e.gradient = deriv::Gradient::ls26;
  session->set_estimator(e);
  ASSERT_NE(session->estimator_job(), nullptr);
  EXPECT_TRUE(session->estimator_job()->get());
  EXPECT_EQ(session->estimator().gradient, deriv::Gradient::ls26);
  ASSERT_EQ(heard.size(), 1u);
  EXPECT_EQ(heard[0], Change::Kind::estimator);
  // The warm-up filled the cache: the histogram that needs the |∇f| array is a hit.
  const std::uint64_t misses = session->memory_report().misses;
  auto r = request(Quantity::value, Quantity::gradmag);
  r.estimator = e;
  r.estimator.outlier_sigmas = 3.0;
  expect_same(session->histogram(r).histogram, stats::compute_histogram(data, r).histogram, "after warm-up");
  EXPECT_EQ(session->memory_report().misses, misses);
}

TEST(SessionHistograms, DeriveEqualsThePipeline) {
  for (const Dataset& data : {test::small_sphere_grid(16), test::small_sphere_mesh(1500)}) {
    auto session = Session::open(data);
    stats::DeriveRequest r;
    r.estimator.smooth_levels = 1;
    const stats::DeriveResult a = session->derive(r), b = stats::derive(data, r);
    EXPECT_EQ(a.values, b.values);
    EXPECT_EQ(a.derivatives.gx, b.derivatives.gx);
    EXPECT_EQ(a.derivatives.gz, b.derivatives.gz);
    EXPECT_EQ(a.derivatives.gradmag, b.derivatives.gradmag);
    EXPECT_EQ(a.derivatives.d2, b.derivatives.d2);
    EXPECT_EQ(a.gradient, b.gradient);
  }
}

TEST(SessionHistograms, DeriveAndSmoothJobsEqualThePipelineAndCanBeCancelled) {
  const Dataset data = test::small_sphere_grid(16);
  auto session = Session::open(data, {.warm_up = false});
  stats::DeriveRequest r;
  r.estimator.smooth_levels = 2;
  const stats::DeriveResult a = session->derive_job(r)->get(), b = stats::derive(data, r);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.derivatives.gx, b.derivatives.gx);
  EXPECT_EQ(a.derivatives.gradmag, b.derivatives.gradmag);
  EXPECT_EQ(a.derivatives.d2, b.derivatives.d2);
  EXPECT_EQ(session->smoothed_job(0, r.estimator)->get(), stats::smooth(data, 0, 2));
  // Bad requests throw at once, not from the job.
  r.time_step = 5;
  EXPECT_THROW(session->derive_job(r), Error);
  EXPECT_THROW(session->smoothed_job(0, {.smooth_levels = -1}), Error);

  // A cancel during a long smoothing stops the job before the smoothed values exist.
  auto big = Session::open(test::small_sphere_grid(64), {.warm_up = false});
  stats::DeriveRequest slow;
  slow.estimator.smooth_levels = stats::kMaxSmoothLevels;
  auto job = big->derive_job(slow);
  while (!job->ready() && job->progress().stage != "smoothing") std::this_thread::sleep_for(std::chrono::milliseconds(1));
  job->cancel();
  EXPECT_THROW(job->get(), Cancelled);
  EXPECT_EQ(big->memory_report().entries, 0u);
}

TEST(SessionHistograms, MemoryIsCountedPerEntry) {
  const Dataset data = test::small_sphere_grid(16);
  auto session = Session::open(data, {.memory_budget = 1 << 26});
  MemoryReport m = session->memory_report();
  EXPECT_EQ(m.used, 0u);
  EXPECT_EQ(m.dataset, data.sample_count() * sizeof(float));
  auto r = request(Quantity::value, Quantity::gradmag);
  r.estimator.outlier_sigmas = 3.0;
  session->histogram(r);
  m = session->memory_report();
  EXPECT_EQ(m.used, 4 * data.sample_count() * sizeof(float));  // gx, gy, gz, |∇f|
  EXPECT_EQ(m.entries, 1u);
  EXPECT_GT(Session::open(data)->memory_report().budget, std::uint64_t{1} << 20);  // half of RAM
}

}  // namespace
}  // namespace volsig
