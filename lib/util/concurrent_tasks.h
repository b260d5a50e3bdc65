#pragma once
// Independent pieces of work run at once: the objective's terms (model/objective_term.h,
// prepare()) — the GP mapping and each activity's dynamics — whose host algebra then
// overlaps the others' device passes, and which use both cores on the CPU backend.
//
// The first task runs on the calling thread, task i > 0 on worker thread i - 1 of one
// process-wide set that lives as long as the process: a backend that keeps state per thread
// (OpenClBackend's command queues) then keeps a bounded number of them, and a task index
// always meets the same thread. Every task runs to its end even when another throws; the
// exceptions come back per task, so that a caller can rethrow the one a sequential run would
// have met first.
//
// The tasks run one after another on the calling thread (the same results, bit for bit, when
// the tasks share nothing) with $TCLVM_THREADS=1, after set_concurrent_tasks(false), in a
// child process after fork() until its first pool is made, and when the pool is busy (a
// task that runs tasks itself, or two threads at once): nothing ever waits for a pool.
#include <exception>
#include <functional>
#include <vector>

namespace tclvm {

std::vector<std::exception_ptr> run_concurrently(const std::vector<std::function<void()>>& tasks);

// As run_concurrently, then rethrows the first task's exception in task order.
void run_concurrently_or_throw(const std::vector<std::function<void()>>& tasks);

// On by default unless $TCLVM_THREADS is 1 (read once); for tests and benchmarks that
// compare the two. Returns the previous setting.
bool set_concurrent_tasks(bool on);
bool concurrent_tasks();

}  // namespace tclvm
