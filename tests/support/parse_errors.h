#pragma once
// The malformed-input tests of the text readers (ASF, AMC): a parse that must fail with a
// ParseError naming the file, the line and what was wrong, checked the same way for each.
#include <catch2/catch.hpp>

#include <string>

#include "util/error.h"

namespace tclvm::test {

// Runs parse() (a reader on a text it calls `file`) expecting a ParseError at `line` of
// `file` whose message contains `what`.
template <class Parse>
void require_parse_error_at(Parse&& parse, const std::string& file, long line, const std::string& what) {
  try {
    parse();
    FAIL("expected a ParseError containing: " << what);
  } catch (const ParseError& e) {
    INFO(e.what());
    CHECK(e.file() == file);
    CHECK(e.line() == line);
    CHECK_THAT(e.what(), Catch::Matchers::Contains(file + ":" + std::to_string(line) + ": ") &&
                             Catch::Matchers::Contains(what));
  }
}

}  // namespace tclvm::test
