// SPDX-License-Identifier: MIT
#pragma once
// FloatBuffer: a field's samples, either owned (a std::vector<float>) or borrowed from
// memory something else owns (a NumPy array) and kept alive by a shared owner handle.
// Reading never copies. Writing goes through own() or writable(), which first copy a
// borrowed buffer into an owned one (copy on write), so the borrowed memory is never
// written by volsig (docs/PYTHON.md, "Arrays without copies").
#include <cstddef>
#include <initializer_list>
#include <memory>
#include <span>
#include <vector>

namespace volsig {

class FloatBuffer {
 public:
  FloatBuffer() = default;
  FloatBuffer(std::vector<float> values) : owned_(std::move(values)) {}  // NOLINT: implicit by design
  FloatBuffer(std::initializer_list<float> values) : owned_(values) {}
  explicit FloatBuffer(std::size_t count, float value = 0.0f) : owned_(count, value) {}

  // `data` stays valid while `owner` lives; the buffer holds `owner` until it is dropped,
  // assigned or written (after which it owns a copy).
  static FloatBuffer borrow(std::span<const float> data, std::shared_ptr<const void> owner);

  // Reading: never copies.
  std::size_t size() const { return owner_ ? borrowed_size_ : owned_.size(); }
  bool empty() const { return size() == 0; }
  const float* data() const { return owner_ ? borrowed_ : owned_.data(); }
  const float& operator[](std::size_t i) const { return data()[i]; }
  const float* begin() const { return data(); }
  const float* end() const { return data() + size(); }
  std::span<const float> span() const { return {data(), size()}; }
  operator std::span<const float>() const { return span(); }  // NOLINT: implicit by design
  std::vector<float> to_vector() const { return {begin(), end()}; }
  bool borrowed() const { return owner_ != nullptr; }

  // Writing: the owned vector (a copy of borrowed samples, made once).
  std::vector<float>& own();
  std::span<float> writable() { return own(); }
  void resize(std::size_t count) { own().resize(count); }
  void reserve(std::size_t count) { own().reserve(count); }
  void push_back(float v) { own().push_back(v); }
  void assign(std::size_t count, float value) {
    release();
    owned_.assign(count, value);
  }
  template <class It>
  void assign(It first, It last) {
    release();
    owned_.assign(first, last);
  }
  void clear() {
    release();
    owned_.clear();
  }

  friend bool operator==(const FloatBuffer& a, const FloatBuffer& b);

 private:
  void release();  // drops a borrowed buffer (leaves the owned vector as it is)

  std::vector<float> owned_;
  const float* borrowed_ = nullptr;
  std::size_t borrowed_size_ = 0;
  std::shared_ptr<const void> owner_;
};

}  // namespace volsig
