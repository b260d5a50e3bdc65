// The drivers' integer-list flags (--latent-dims, --inducing-list, --trials, figures'
// --seeds): items and ranges A-B in the order given, every bad item refused by name.
#include <catch2/catch.hpp>

#include <vector>

#include "common/driver.h"
#include "util/error.h"

using Catch::Matchers::Contains;
using tclvm::experiments::parse_int_list;

TEST_CASE("parse_int_list takes items and ranges in the order given", "[experiments][flags]") {
  CHECK(parse_int_list("latent-dims", "3,4,5", 1, 59) == std::vector<int>{3, 4, 5});
  CHECK(parse_int_list("seeds", "1-4,7", 0, 100) == std::vector<int>{1, 2, 3, 4, 7});
  CHECK(parse_int_list("seeds", "5-5", 0, 100) == std::vector<int>{5});
  CHECK(parse_int_list("seeds", "0-2,2", 0, 100) == std::vector<int>{0, 1, 2, 2});
}

TEST_CASE("parse_int_list refuses bad items, reversed ranges and values out of range by name", "[experiments][flags]") {
  const auto refused = [](const std::string& text, const std::string& message) {
    INFO(text);
    CHECK_THROWS_WITH(parse_int_list("seeds", text, 1, 10), Contains(message));
  };
  refused("", "--seeds: empty list");
  refused("3,x", "--seeds 3,x: expected a comma-separated list of integers or ranges A-B in [1, 10], got 'x'");
  refused("4-2", "got '4-2' (a range's first end is the smaller)");
  refused("0-3", "got '0-3'");   // below lo
  refused("8-11", "got '8-11'"); // above hi
  refused("-3", "got '-3'");     // a negative number, not a range
  refused("2-", "got '2-'");
  refused("2--4", "got '2--4'");
  refused("1.5", "got '1.5'");
  refused("3,,4", "got ''");
}
