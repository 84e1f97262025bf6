// SPDX-License-Identifier: MIT
#include "volsig/float_buffer.hpp"

#include <algorithm>

namespace volsig {

FloatBuffer FloatBuffer::borrow(std::span<const float> data, std::shared_ptr<const void> owner) {
  FloatBuffer b;
  if (!owner) {  // nothing keeps the memory alive: the only safe reading is a copy
    b.owned_.assign(data.begin(), data.end());
    return b;
  }
  b.borrowed_ = data.data();
  b.borrowed_size_ = data.size();
  b.owner_ = std::move(owner);
  return b;
}

std::vector<float>& FloatBuffer::own() {
  if (owner_) {
    owned_.assign(borrowed_, borrowed_ + borrowed_size_);
    release();
  }
  return owned_;
}

void FloatBuffer::release() {
  owner_.reset();
  borrowed_ = nullptr;
  borrowed_size_ = 0;
}

bool operator==(const FloatBuffer& a, const FloatBuffer& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end());
}

}  // namespace volsig
