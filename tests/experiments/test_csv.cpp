// The drivers' result files: append_csv_row keeps the rows a run finished and refuses to
// mix headers; write_csv writes a whole file at once (what a cross-validation trial is
// done by), quoting fields, and leaves the old file whole when a row is wrong.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "common/csv.h"
#include "support/paths.h"
#include "util/error.h"

using Catch::Matchers::Contains;
using namespace tclvm;
namespace fs = std::filesystem;

namespace {
std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("write_csv writes the whole file at once and keeps the old one on a bad row", "[experiments][csv]") {
  const fs::path file = test::temp_dir("csv_whole") / "t.csv";
  experiments::write_csv(file, {"a", "b"}, {{"1", "x,y"}, {"2", "say \"hi\""}});
  CHECK(read(file) == "a,b\n1,\"x,y\"\n2,\"say \"\"hi\"\"\"\n");
  experiments::write_csv(file, {"a", "b"}, {{"3", "z"}});  // replaced, not appended
  CHECK(read(file) == "a,b\n3,z\n");
  CHECK_THROWS_WITH(experiments::write_csv(file, {"a", "b"}, {{"4", "w"}, {"5"}}),
                    Contains(file.string()) && Contains("1 fields for 2 columns"));
  CHECK(read(file) == "a,b\n3,z\n");
  for (const auto& e : fs::directory_iterator(file.parent_path()))  // no temporary left behind
    CHECK(e.path().filename() == "t.csv");
  CHECK_THROWS_WITH(experiments::write_csv(file.parent_path() / "no" / "t.csv", {"a"}, {{"1"}}), Contains("no"));
}

TEST_CASE("append_csv_row adds rows under one header and refuses another", "[experiments][csv]") {
  const fs::path file = test::temp_dir("csv_append") / "r.csv";
  experiments::append_csv_row(file, {"a", "b"}, {"1", "2"});
  experiments::append_csv_row(file, {"a", "b"}, {"3", "4"});
  CHECK(read(file) == "a,b\n1,2\n3,4\n");
  CHECK_THROWS_WITH(experiments::append_csv_row(file, {"a", "c"}, {"5", "6"}), Contains("has the header 'a,b'"));
  CHECK_THROWS_WITH(experiments::append_csv_row(file, {"a", "b"}, {"5"}), Contains("1 fields for 2 columns"));
  CHECK(experiments::begin_csv(file, true) == false);
  CHECK(fs::exists(file));
  CHECK(experiments::begin_csv(file, false) == true);
  CHECK(!fs::exists(file));
}
