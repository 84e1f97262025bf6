// SPDX-License-Identifier: MIT
#pragma once
// Errors on one rank made every rank's: local work that throws on some ranks and not on
// others would leave the others waiting in the next collective.
#include <exception>
#include <new>
#include <string>

#include "dist/diy_layer.hpp"
#include "volsig/error.hpp"

namespace volsig::dist::detail {

// Runs `work` (local work only: no collective inside) on every rank; when any rank fails,
// every rank throws the error of the lowest failing one.
template <class Work>
void agreed(Work&& work) {
  std::string mine;
  const auto encode = [](const Error& e) { return e.file() + '\x1f' + e.field() + '\x1f' + e.detail(); };
  try {
    work();
  } catch (const Error& e) {
    mine = encode(e);
  } catch (const std::bad_alloc&) {
    mine = encode(Error("", "", "out of memory on rank " + std::to_string(layer::rank())));
  } catch (const std::exception& e) {
    mine = encode(Error("", "", e.what()));
  }
  const std::string first = layer::first_error(mine);
  if (first.empty()) return;
  const std::size_t a = first.find('\x1f'), b = first.find('\x1f', a + 1);
  throw Error(first.substr(0, a), first.substr(a + 1, b - a - 1), first.substr(b + 1));
}

}  // namespace volsig::dist::detail
