#pragma once
// Switches the objective's terms at once (util/concurrent_tasks.h) on or off for one scope and
// restores the process's setting when the test ends, passed or not.
#include "util/concurrent_tasks.h"

namespace tclvm::test {

class ConcurrencySetting {
 public:
  explicit ConcurrencySetting(bool on) : before_(set_concurrent_tasks(on)) {}
  ConcurrencySetting(const ConcurrencySetting&) = delete;
  ConcurrencySetting& operator=(const ConcurrencySetting&) = delete;
  ~ConcurrencySetting() { set_concurrent_tasks(before_); }

 private:
  bool before_;
};

}  // namespace tclvm::test
