#pragma once
// Text helpers shared by the motion-capture readers and writers (ASF, AMC, BVH): line
// splitting that accepts CRLF, whitespace tokens, strict number parsing, and the
// shortest decimal form of a double that reads back to the same double.
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tclvm::mocap::text {

struct Line {
  long number = 0;           // 1-based line number in the file
  std::string_view content;  // without the line ending ("\n", "\r\n" or a lone "\r")
};

// Every line of text (views into it), CR/LF/CRLF endings removed.
std::vector<Line> split_lines(std::string_view text);

// Whitespace-separated tokens (spaces, tabs, stray CRs).
std::vector<std::string_view> tokens(std::string_view line);
// The same into `out` (cleared first), so that a reader of 10^6 lines reuses one vector.
void tokens(std::string_view line, std::vector<std::string_view>& out);

// The whole token as a finite double (or +-inf when allow_infinite), else nullopt.
// Accepts what strtod accepts for plain decimals, incl. "1e-015" and a leading '+'.
std::optional<double> to_double(std::string_view token, bool allow_infinite = false);
// The whole token as an integer, else nullopt.
std::optional<long> to_long(std::string_view token);

// Shortest decimal representation that parses back to exactly v (std::to_chars).
std::string format_double(double v);

// The whole file; tclvm::Error naming the path (and `what`, e.g. "ASF skeleton") when it
// cannot be read or is a directory.
std::string read_file(const std::filesystem::path& file, const char* what);
// The first `bytes` bytes of a file (fewer when it is shorter), as read_file reads them: for a
// header, without reading a whole motion file.
std::string read_head(const std::filesystem::path& file, std::size_t bytes, const char* what);
// The file opened for reading (binary); tclvm::Error naming `what` and the file when it is
// missing, a directory, not a regular file (a FIFO would block) or unreadable.
std::ifstream open_for_reading(const std::filesystem::path& file, const char* what);

// Writes text to file atomically (util/safe_file.h); tclvm::Error naming the path on failure.
void write_file(const std::filesystem::path& file, const std::string& text, const char* what);

// "'abc'" with non-printable characters escaped, for error messages; a token longer than
// 64 bytes is cut there and its size given ("'abc...' (10485760 bytes)").
std::string quote(std::string_view s);

}  // namespace tclvm::mocap::text
