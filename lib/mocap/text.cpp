#include "mocap/text.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>

#include "util/error.h"
#include "util/safe_file.h"

namespace tclvm::mocap::text {

std::vector<Line> split_lines(std::string_view text) {
  std::vector<Line> lines;
  long number = 1;
  std::size_t start = 0;
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    const char c = text[i];
    if (c == '\n' || c == '\r') {
      lines.push_back({number++, text.substr(start, i - start)});
      if (c == '\r' && i + 1 < n && text[i + 1] == '\n') ++i;  // CRLF is one ending
      start = ++i;
    } else {
      ++i;
    }
  }
  if (start < n) lines.push_back({number, text.substr(start)});
  return lines;
}

static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  tokens(line, out);
  return out;
}

void tokens(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    std::size_t j = i;
    while (j < line.size() && !is_space(line[j])) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
}

std::optional<double> to_double(std::string_view token, bool allow_infinite) {
  if (token.empty()) return std::nullopt;
  if (token.front() == '+') token.remove_prefix(1);  // from_chars rejects a leading '+'
  if (token.empty() || token.front() == '+') return std::nullopt;
  double v = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
  if (ec != std::errc() || ptr != token.data() + token.size()) return std::nullopt;
  if (std::isnan(v)) return std::nullopt;
  if (std::isinf(v) && !allow_infinite) return std::nullopt;
  return v;
}

std::optional<long> to_long(std::string_view token) {
  if (token.empty()) return std::nullopt;
  if (token.front() == '+') token.remove_prefix(1);
  long v = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
  if (ec != std::errc() || ptr != token.data() + token.size() || token.empty()) return std::nullopt;
  return v;
}

std::string format_double(double v) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec != std::errc()) throw Error("format_double: cannot format a double");
  return std::string(buf, ptr);
}

std::ifstream open_for_reading(const std::filesystem::path& file, const char* what) {
  {
    std::error_code ec;
    const auto status = std::filesystem::status(file, ec);
    // An ifstream opens a directory and reads nothing: say what it is, not "empty file".
    if (std::filesystem::is_directory(status))
      throw Error(std::string("cannot read ") + what + " '" + file.string() + "': it is a directory, expected a file");
    // A FIFO or a device would block the read or never end.
    if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
      throw Error(std::string("cannot read ") + what + " '" + file.string() + "': not a regular file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::error_code ec;
    const bool exists = std::filesystem::exists(file, ec);
    throw Error(std::string("cannot read ") + what + " '" + file.string() + "': " +
                (exists ? "file exists but cannot be opened" : "no such file"));
  }
  return in;
}

namespace {
// A UTF-8 byte-order mark (editors on Windows write one) is not part of the text: with it
// the first line's keyword ("#!OML:ASF", "HIERARCHY") was not recognised.
std::string without_byte_order_mark(std::string text) {
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  return text;
}
}  // namespace

std::string read_file(const std::filesystem::path& file, const char* what) {
  std::ifstream in = open_for_reading(file, what);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(std::string("error while reading ") + what + " '" + file.string() + "'");
  return without_byte_order_mark(ss.str());
}

std::string read_head(const std::filesystem::path& file, std::size_t bytes, const char* what) {
  std::ifstream in = open_for_reading(file, what);
  std::string head(bytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  if (in.bad()) throw Error(std::string("error while reading ") + what + " '" + file.string() + "'");
  head.resize(static_cast<std::size_t>(in.gcount()));
  return without_byte_order_mark(std::move(head));
}

void write_file(const std::filesystem::path& file, const std::string& content, const char* what) {
  write_file_atomically(file.string(), content, what);
}

std::string quote(std::string_view s) {
  // A message quotes what was found, not a whole 10 MiB token: the start and its size.
  constexpr std::size_t kShown = 64;
  std::string suffix = "'";
  if (s.size() > kShown) {
    suffix = "...' (" + std::to_string(s.size()) + " bytes)";
    s = s.substr(0, kShown);
  }
  std::string out = "'";
  for (unsigned char c : s) {
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out + suffix;
}

}  // namespace tclvm::mocap::text
