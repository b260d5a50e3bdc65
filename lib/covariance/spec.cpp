// The kernel spec grammar, a recursive descent over
//   spec  := name [ "(" spec { "," spec } ")" ]
//   top   := spec { "," spec }          (several at the top level: their sum, as format 1 read)
//   name  := [a-z0-9_]+                  (a row of the registry)
// with spaces allowed between tokens. Every name is looked up in the registry. A spec is at
// most kMaxSpecLength characters and nests at most kMaxDepth parts deep: the descent recurses
// once a level, and every composite names its parts (names and parameter names grow with the
// depth), so a spec read from a damaged or hostile model file must not run the stack out or
// take memory quadratic in its length.
#include <cctype>

#include "covariance/registry.h"
#include "util/error.h"
#include "util/text_cursor.h"

namespace tclvm::covariance {
namespace {

constexpr std::size_t kMaxSpecLength = 4096;
constexpr int kMaxDepth = 32;

// The spec as an error message quotes it: whole when short, else its start.
std::string quoted(const std::string& spec) {
  return spec.size() <= 120 ? spec : spec.substr(0, 100) + "... (" + std::to_string(spec.size()) + " characters)";
}

class SpecParser : TextCursor {
 public:
  SpecParser(const std::string& spec, Index dim) : TextCursor(spec), dim_(dim) {}

  std::unique_ptr<Covariance> top() {
    Parts parts;
    parts.push_back(spec());
    while (accept(',')) parts.push_back(spec());
    skip_spaces();
    if (pos_ != s_.size()) fail("unexpected '" + std::string(1, s_[pos_]) + "'");
    if (parts.size() == 1) return std::move(parts[0]);
    return find_kernel("sum", where()).make(dim_, std::move(parts));
  }

 private:
  std::unique_ptr<Covariance> spec(int depth = 0) {
    if (depth > kMaxDepth) fail("parts nested more than " + std::to_string(kMaxDepth) + " deep");
    skip_spaces();
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_')) ++pos_;
    if (pos_ == start) fail("expected a kernel name (" + kernel_names() + ")");
    const std::string name = s_.substr(start, pos_ - start);
    const KernelEntry& e = find_kernel(name, where(start));
    Parts parts;
    if (accept('(')) {
      if (!e.takes_parts) fail(name + " takes no arguments", start);
      do parts.push_back(spec(depth + 1));
      while (accept(','));
      if (!accept(')')) fail("expected ',' or ')'");
    } else if (e.takes_parts) {
      fail(name + " needs its parts, e.g. " + name + "(rbf,white)", start);
    }
    return e.make(dim_, std::move(parts));
  }

  std::string where(std::size_t at) const {
    return "kernel '" + quoted(s_) + "' at character " + std::to_string(at + 1);
  }
  std::string where() const { return where(pos_); }
  [[noreturn]] void fail(const std::string& what, std::size_t at) const { throw Error(where(at) + ": " + what); }
  [[noreturn]] void fail(const std::string& what) const { fail(what, pos_); }

  const Index dim_;
};

}  // namespace

std::unique_ptr<Covariance> make_covariance(const std::string& spec, Index input_dim) {
  if (input_dim < 1)
    throw Error("kernel '" + quoted(spec) + "': input dimension must be >= 1, got " + std::to_string(input_dim));
  if (spec.size() > kMaxSpecLength)
    throw Error("kernel '" + quoted(spec) + "': longer than " + std::to_string(kMaxSpecLength) + " characters");
  return SpecParser(spec, input_dim).top();
}

}  // namespace tclvm::covariance
