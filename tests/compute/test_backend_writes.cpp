// Backend::write takes the host values at the call. OpenClBackend does not wait for a small
// write (it queues a copy kept until the next blocking call: each wait on PoCL is a device
// round trip), so these tests change and free the host memory right after each write and
// queue more writes than the copies' cap between two waits.
#include <catch2/catch.hpp>

#include <memory>

#include "support/backends.h"
#include "support/random.h"

using namespace tclvm::compute;
using Eigen::MatrixXd;

TEST_CASE("a write takes the host values at the call: changing or freeing them at once changes nothing",
          "[compute]") {
  for (Backend* b : tclvm::test::test_backends()) {
    INFO(b->name());
    for (const Eigen::Index rows : {3, 200000}) {  // 24 B and 1.6 MB: below and above the copy limit
      const MatrixXd first = tclvm::test::gaussian_matrix(rows, 1, 11),
                      second = tclvm::test::gaussian_matrix(rows, 1, 12);
      DeviceMatrix d = b->allocate(rows, 1), acc = b->allocate(rows, 1);
      b->fill(0, acc);
      auto host = std::make_unique<MatrixXd>(first);
      b->write(*host, d);
      *host = second;  // before the write has run, if it is queued
      b->axpy(1.0, d, acc);
      b->write(*host, d);
      host.reset();  // freed before the second write has run, if it is queued
      b->axpy(2.0, d, acc);
      CHECK(b->download(acc) == first + 2.0 * second);
    }
  }
}

TEST_CASE("many small writes with no wait between arrive in order, past the queued copies' cap", "[compute]") {
  for (Backend* b : tclvm::test::test_backends()) {
    INFO(b->name());
    const Eigen::Index rows = 8192;  // 64 KiB a write, 320 of them: 20 MiB queued without a wait
    DeviceMatrix d = b->allocate(rows, 1), acc = b->allocate(rows, 1);
    b->fill(0, acc);
    MatrixXd host(rows, 1), expected = MatrixXd::Zero(rows, 1);
    for (int i = 0; i < 320; ++i) {
      host.setConstant(i + 0.25);
      b->write(host, d);
      b->axpy(1.0, d, acc);
      expected.array() += i + 0.25;
    }
    CHECK(b->download(acc) == expected);
  }
}
