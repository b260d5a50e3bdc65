// util/concurrent_tasks.h: tasks run at once on fixed threads, every one to its end, their
// errors per task; in order on the caller when switched off, nested, or in a child of fork().
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <set>
#include <stdexcept>
#include <thread>

#include "support/concurrency_setting.h"
#include "util/concurrent_tasks.h"

using namespace tclvm;
using tclvm::test::ConcurrencySetting;

namespace {
// Three tasks that record the thread each ran on.
std::vector<std::thread::id> threads_of_three_tasks() {
  std::vector<std::thread::id> ids(3);
  std::vector<std::function<void()>> tasks;
  for (int i = 0; i < 3; ++i) tasks.push_back([&ids, i] { ids[i] = std::this_thread::get_id(); });
  run_concurrently_or_throw(tasks);
  return ids;
}
}  // namespace

TEST_CASE("tasks run at once, the first on the caller, each index on the same thread every time", "[util][threads]") {
  ConcurrencySetting on(true);
  const auto a = threads_of_three_tasks(), b = threads_of_three_tasks();
  CHECK(a[0] == std::this_thread::get_id());
  CHECK(std::set<std::thread::id>(a.begin(), a.end()).size() == 3);
  CHECK(a == b);
  // At once indeed: two tasks that each wait for the other finish.
  std::atomic<int> arrived{0};
  auto meet = [&arrived] {
    ++arrived;
    while (arrived.load() < 2) std::this_thread::yield();
  };
  run_concurrently_or_throw({meet, meet});
  CHECK(arrived.load() == 2);
}

TEST_CASE("every task runs to its end, errors come back per task and the first in order is rethrown", "[util][threads]") {
  for (const bool concurrent : {true, false}) {
    CAPTURE(concurrent);
    ConcurrencySetting s(concurrent);
    std::atomic<int> ran{0};
    const std::vector<std::function<void()>> tasks = {
        [&] { ++ran; },
        [&] {
          ++ran;
          throw std::runtime_error("second");
        },
        [&] {
          ++ran;
          throw std::runtime_error("third");
        }};
    const auto errors = run_concurrently(tasks);
    CHECK(ran.load() == 3);
    REQUIRE(errors.size() == 3);
    CHECK_FALSE(errors[0]);
    CHECK_THROWS_WITH(std::rethrow_exception(errors[1]), "second");
    CHECK_THROWS_WITH(std::rethrow_exception(errors[2]), "third");
    CHECK_THROWS_WITH(run_concurrently_or_throw(tasks), "second");
    CHECK(ran.load() == 6);
  }
}

TEST_CASE("switched off, nested or in a forked child, tasks still run (in order where the pool is not theirs)",
          "[util][threads]") {
  {
    ConcurrencySetting off(false);
    const auto ids = threads_of_three_tasks();
    for (const auto& id : ids) CHECK(id == std::this_thread::get_id());
  }
  ConcurrencySetting on(true);
  // A task that runs tasks itself: the pool is busy, so they run in order on its thread.
  std::vector<std::thread::id> inner;
  std::thread::id outer;
  run_concurrently_or_throw({[] {}, [&] {
                               outer = std::this_thread::get_id();
                               inner = threads_of_three_tasks();
                             }});
  for (const auto& id : inner) CHECK(id == outer);
  // A child of fork() has none of its parent's workers: it makes its own.
  threads_of_three_tasks();  // the parent's pool exists
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const auto ids = threads_of_three_tasks();
    const bool ok = ids[0] == std::this_thread::get_id() && std::set<std::thread::id>(ids.begin(), ids.end()).size() == 3;
    _exit(ok ? 0 : 1);
  }
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
}
