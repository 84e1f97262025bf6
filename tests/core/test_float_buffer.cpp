// SPDX-License-Identifier: MIT
// FloatBuffer: reading a borrowed buffer never copies, the owner lives exactly as long as a
// buffer borrows from it, and a write copies first, leaving the borrowed memory untouched.
#include <memory>
#include <numeric>
#include <vector>

#include "support/test_support.hpp"
#include "volsig/float_buffer.hpp"

namespace volsig {
namespace {

// Memory something else owns (as a NumPy array's), with a handle that says when it is freed.
struct Foreign {
  std::shared_ptr<std::vector<float>> memory;
  std::weak_ptr<std::vector<float>> watch;
  explicit Foreign(std::size_t n) : memory(std::make_shared<std::vector<float>>(n)), watch(memory) {
    std::iota(memory->begin(), memory->end(), 0.0f);
  }
};

TEST(FloatBuffer, ReadingABorrowedBufferSeesTheOwnersMemory) {
  Foreign f(10);
  const FloatBuffer b = FloatBuffer::borrow(*f.memory, f.memory);
  EXPECT_TRUE(b.borrowed());
  EXPECT_EQ(b.data(), f.memory->data());  // the same memory, not a copy
  EXPECT_EQ(b.size(), 10u);
  EXPECT_EQ(b[7], 7.0f);
  const std::span<const float> s = b;
  EXPECT_EQ(s.data(), f.memory->data());
}

TEST(FloatBuffer, TheOwnerLivesWhileAnyCopyBorrows) {
  Foreign f(4);
  FloatBuffer a = FloatBuffer::borrow(*f.memory, f.memory);
  f.memory.reset();
  EXPECT_FALSE(f.watch.expired());  // `a` holds it
  FloatBuffer b = a;                // a copy shares the borrowed memory
  EXPECT_EQ(b.data(), a.data());
  a = FloatBuffer{};
  EXPECT_FALSE(f.watch.expired());  // `b` still holds it
  EXPECT_EQ(b[3], 3.0f);
  b = FloatBuffer{};
  EXPECT_TRUE(f.watch.expired());
}

TEST(FloatBuffer, WritingCopiesFirstAndLetsTheOwnerGo) {
  Foreign f(5);
  const float* foreign = f.memory->data();
  FloatBuffer b = FloatBuffer::borrow(*f.memory, f.memory);
  const auto memory = f.memory;  // keep the memory to look at it after the buffer lets go
  f.memory.reset();
  b.own()[2] = 100.0f;
  EXPECT_FALSE(b.borrowed());
  EXPECT_NE(b.data(), foreign);
  EXPECT_EQ(b[2], 100.0f);
  EXPECT_EQ(b[4], 4.0f);            // the rest copied
  EXPECT_EQ((*memory)[2], 2.0f);    // the borrowed memory was not written
  EXPECT_EQ(memory.use_count(), 1);  // the buffer no longer holds the owner
}

TEST(FloatBuffer, AssignAndClearDropTheBorrowWithoutCopying) {
  Foreign f(3);
  FloatBuffer b = FloatBuffer::borrow(*f.memory, f.memory);
  f.memory.reset();
  const std::vector<float> other{9, 8};
  b.assign(other.begin(), other.end());
  EXPECT_TRUE(f.watch.expired());
  EXPECT_EQ(b, (FloatBuffer{9, 8}));
  b.clear();
  EXPECT_TRUE(b.empty());
}

TEST(FloatBuffer, WithoutAnOwnerBorrowingCopies) {
  std::vector<float> v{1, 2, 3};
  const FloatBuffer b = FloatBuffer::borrow(v, nullptr);
  EXPECT_FALSE(b.borrowed());
  EXPECT_NE(b.data(), v.data());
  v[0] = 50;  // the caller's memory may change or go: the buffer has its own copy
  EXPECT_EQ(b[0], 1.0f);
}

TEST(FloatBuffer, AnOwnedCopyIsIndependent) {
  FloatBuffer a(std::vector<float>{1, 2, 3});
  FloatBuffer b = a;
  b.own()[0] = 7;
  EXPECT_EQ(a[0], 1.0f);
  EXPECT_FALSE(a == b);
  b.own()[0] = 1;
  EXPECT_TRUE(a == b);
}

}  // namespace
}  // namespace volsig
