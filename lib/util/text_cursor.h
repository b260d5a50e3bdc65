#pragma once
// A hand-written parser's place in its text (the kernel spec grammar, the tests' JSON
// reader): the spaces between tokens skipped, a character taken when it comes next.
#include <cctype>
#include <cstddef>
#include <string>

namespace tclvm {

class TextCursor {
 protected:
  explicit TextCursor(const std::string& text) : s_(text) {}

  void skip_spaces() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  // After any spaces: true, and past it, when the next character is c.
  bool accept(char c) {
    skip_spaces();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }

  const std::string& s_;  // the text (the parser's caller keeps it alive)
  std::size_t pos_ = 0;   // the next character
};

}  // namespace tclvm
