#include "util/concurrent_tasks.h"

#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <thread>

#include "util/error.h"

namespace tclvm {
namespace {

std::atomic<int> g_enabled{-1};  // -1: not read from $TCLVM_THREADS yet

bool enabled_from_environment() {
  const char* env = std::getenv("TCLVM_THREADS");
  if (!env || !*env) return true;
  if (std::strcmp(env, "1") == 0) return false;
  if (std::strcmp(env, "0") == 0 || std::strcmp(env, "auto") == 0) return true;
  throw Error(std::string("$TCLVM_THREADS must be 1 (terms one after another), 0 or auto (at once), got '") + env +
              "'");
}

// One worker: a thread that waits for a task, runs it, and says so.
struct Worker {
  std::mutex m;
  std::condition_variable cv;
  const std::function<void()>* task = nullptr;
  std::exception_ptr error;
  bool done = false;
  std::thread thread;

  Worker() : thread([this] { loop(); }) { thread.detach(); }  // lives as long as the process
  void loop() {
    std::unique_lock<std::mutex> lock(m);
    for (;;) {
      cv.wait(lock, [this] { return task != nullptr; });
      const std::function<void()>* t = task;
      lock.unlock();
      std::exception_ptr e;
      try {
        (*t)();
      } catch (...) {
        e = std::current_exception();
      }
      lock.lock();
      error = e;
      task = nullptr;
      done = true;
      cv.notify_all();
    }
  }
  void start(const std::function<void()>& t) {
    std::lock_guard<std::mutex> lock(m);
    task = &t;
    done = false;
    error = nullptr;
    cv.notify_all();
  }
  std::exception_ptr wait() {
    std::unique_lock<std::mutex> lock(m);
    cv.wait(lock, [this] { return done; });
    return error;
  }
};

// The process's workers. Never destroyed (its detached threads wait on it until exit), and
// made anew in a child of fork(), which has none of its parent's threads.
struct Pool {
  pid_t owner = getpid();
  std::mutex busy;
  std::vector<Worker*> workers;  // grown on demand, never shrunk
};

std::mutex g_pool_mutex;
Pool* g_pool = nullptr;

Pool& pool() {
  std::lock_guard<std::mutex> lock(g_pool_mutex);
  if (!g_pool || g_pool->owner != getpid()) g_pool = new Pool;  // the parent's, if any, is left as it is
  return *g_pool;
}

std::vector<std::exception_ptr> run_in_order(const std::vector<std::function<void()>>& tasks) {
  std::vector<std::exception_ptr> errors(tasks.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) try {
      tasks[i]();
    } catch (...) {
      errors[i] = std::current_exception();
    }
  return errors;
}

}  // namespace

bool concurrent_tasks() {
  int e = g_enabled.load();
  if (e < 0) {
    e = enabled_from_environment() ? 1 : 0;
    g_enabled.store(e);
  }
  return e != 0;
}

bool set_concurrent_tasks(bool on) {
  const bool before = concurrent_tasks();
  g_enabled.store(on ? 1 : 0);
  return before;
}

std::vector<std::exception_ptr> run_concurrently(const std::vector<std::function<void()>>& tasks) {
  if (!concurrent_tasks() || tasks.size() < 2) return run_in_order(tasks);  // reads a bad $TCLVM_THREADS either way
  Pool& p = pool();
  std::unique_lock<std::mutex> busy(p.busy, std::try_to_lock);
  if (!busy.owns_lock()) return run_in_order(tasks);
  while (p.workers.size() + 1 < tasks.size()) p.workers.push_back(new Worker);
  for (std::size_t i = 1; i < tasks.size(); ++i) p.workers[i - 1]->start(tasks[i]);
  std::vector<std::exception_ptr> errors(tasks.size());
  try {
    tasks[0]();
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (std::size_t i = 1; i < tasks.size(); ++i) errors[i] = p.workers[i - 1]->wait();
  return errors;
}

void run_concurrently_or_throw(const std::vector<std::function<void()>>& tasks) {
  for (const std::exception_ptr& e : run_concurrently(tasks))
    if (e) std::rethrow_exception(e);
}

}  // namespace tclvm
