// SPDX-License-Identifier: MIT
#include "volsig/atomic_file.hpp"

#include <unistd.h>

#include <array>
#include <atomic>
#include <cstring>
#include <fstream>
#include <system_error>

#include "volsig/error.hpp"

namespace volsig {

namespace {

// Pending temporaries, readable from a signal handler: a fixed table of NUL-terminated
// paths, each guarded by an atomic "in use" flag (no locks, no allocation on the read side).
constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 claimed (being filled), 2 pending temporary
  char path[kPathMax];
};
std::array<Slot, kSlots> g_slots;
std::atomic<unsigned> g_counter{0};

int claim(const std::string& path) {
  if (path.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_slots[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      g_slots[i].state.store(2);
      return i;
    }
  }
  return -1;  // table full: the temporary is still removed by the destructor
}

void release(int slot) {
  if (slot >= 0) g_slots[slot].state.store(0);
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  const auto dir = target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
  // Built by appending: GCC 12 gives a false -Wrestrict on chains of operator+.
  std::string name(1, '.');
  name.append(target_.stem().string());
  name.append(".volsig-tmp-");
  name.append(std::to_string(::getpid()));
  name.push_back('-');
  name.append(std::to_string(g_counter++));
  name.append(target_.extension().string());
  temporary_ = dir / name;
  slot_ = claim(temporary_.string());
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
  }
  release(slot_);
}

void AtomicFile::commit() {
  std::error_code ec;
  if (!std::filesystem::exists(temporary_, ec))
    throw Error(target_.string(), "", "writer produced no output");
  std::filesystem::rename(temporary_, target_, ec);
  if (ec) throw Error(target_.string(), "", "cannot rename temporary into place: " + ec.message());
  committed_ = true;
  release(slot_);
  slot_ = -1;
}

void remove_pending_temporaries() noexcept {
  for (auto& s : g_slots)
    if (s.state.load() == 2) ::unlink(s.path);
}

void write_file_atomically(const std::filesystem::path& path, const std::string& contents) {
  AtomicFile file(path);
  {
    std::ofstream out(file.temporary(), std::ios::binary);
    out << contents;
    out.close();
    if (!out) throw Error(path.string(), "", "cannot write the file");
  }
  file.commit();
}

}  // namespace volsig
