// SPDX-License-Identifier: MIT
#include "volsig/read_cancel.hpp"

#include "volsig/error.hpp"

namespace volsig::io {

namespace {

// Per thread: a read runs on one thread, and readers on other threads are not affected.
thread_local const std::atomic<bool>* current = nullptr;

}  // namespace

ReadCancelScope::ReadCancelScope(const std::atomic<bool>& cancel) : previous_(current) { current = &cancel; }

ReadCancelScope::~ReadCancelScope() { current = previous_; }

void check_read_cancelled() {
  if (current != nullptr && current->load(std::memory_order_relaxed)) throw Cancelled();
}

}  // namespace volsig::io
