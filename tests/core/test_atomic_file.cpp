// SPDX-License-Identifier: MIT
#include <fstream>

#include "support/test_support.hpp"
#include "volsig/atomic_file.hpp"
#include "volsig/error.hpp"

namespace volsig {
namespace {

using test::TempDir;

TEST(AtomicFile, TargetAppearsOnlyOnCommit) {
  TempDir dir;
  const auto target = dir / "out.vti";
  {
    AtomicFile f(target);
    EXPECT_EQ(f.temporary().parent_path(), target.parent_path());
    EXPECT_EQ(f.temporary().extension(), ".vti");  // writers that look at it still work
    std::ofstream(f.temporary()) << "data";
    EXPECT_FALSE(std::filesystem::exists(target));
    f.commit();
  }
  EXPECT_EQ(test::read_text(target), "data");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

TEST(AtomicFile, AbandonedTemporaryIsRemovedAndOldTargetKept) {
  TempDir dir;
  const auto target = dir / "out.nrrd";
  test::write_text(target, "old");
  {
    AtomicFile f(target);
    std::ofstream(f.temporary()) << "partial";
    // no commit: a failure half-way
  }
  EXPECT_EQ(test::read_text(target), "old");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

TEST(AtomicFile, SignalCleanupRemovesPendingTemporaries) {
  TempDir dir;
  AtomicFile a(dir / "a.off"), b(dir / "b.off");
  std::ofstream(a.temporary()) << "x";
  std::ofstream(b.temporary()) << "y";
  remove_pending_temporaries();
  EXPECT_FALSE(std::filesystem::exists(a.temporary()));
  EXPECT_FALSE(std::filesystem::exists(b.temporary()));
}

TEST(AtomicFile, CommitWithoutOutputIsAnError) {
  TempDir dir;
  AtomicFile f(dir / "never.nrrd");
  EXPECT_THROW(f.commit(), Error);
}

}  // namespace
}  // namespace volsig
