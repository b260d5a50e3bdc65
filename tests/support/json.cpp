#include "support/json.h"

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "util/text_cursor.h"

namespace tclvm::test {

class JsonParser : TextCursor {
 public:
  JsonParser(const std::string& text, const std::string& source) : TextCursor(text), source_(source) {}

  Json document() {
    Json v = value(source_ + ": ");
    skip_spaces();
    if (pos_ != s_.size()) fail("end of input");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& expected) {
    long line = 1;
    for (std::size_t k = 0; k < pos_ && k < s_.size(); ++k) line += s_[k] == '\n';
    std::string got = pos_ < s_.size() ? std::string("'") + s_[pos_] + "'" : "end of input";
    throw std::runtime_error(source_ + ":" + std::to_string(line) + ": expected " + expected +
                             ", got " + got);
  }
  void expect(char c) {
    if (!accept(c)) fail(std::string("'") + c + "'");
  }
  std::string str() {
    expect('"');
    std::string out;
    while (pos_ < s_.size() && s_[pos_] != '"') {
      char c = s_[pos_++];
      if (c == '\\') {
        if (pos_ >= s_.size()) fail("an escape character");
        char e = s_[pos_++];
        switch (e) {
          case 'n': out += '\n'; break;
          case 't': out += '\t'; break;
          case 'r': out += '\r'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case 'u': {
            if (pos_ + 4 > s_.size()) fail("4 hex digits");
            unsigned code = std::stoul(s_.substr(pos_, 4), nullptr, 16);
            pos_ += 4;
            // ASCII is all the oracles need; other code points become '?'.
            out += code < 128 ? static_cast<char>(code) : '?';
            break;
          }
          default: out += e;
        }
      } else {
        out += c;
      }
    }
    expect('"');
    return out;
  }
  Json value(const std::string& path) {
    skip_spaces();
    Json v;
    v.path_ = path;
    if (pos_ >= s_.size()) fail("a value");
    char c = s_[pos_];
    if (c == '{') {
      ++pos_;
      v.type_ = Json::Type::Object;
      if (accept('}')) return v;
      do {
        skip_spaces();
        std::string key = str();
        expect(':');
        v.object_[key] = value(path + "." + key);
      } while (accept(','));
      expect('}');
    } else if (c == '[') {
      ++pos_;
      v.type_ = Json::Type::Array;
      if (accept(']')) return v;
      do {
        v.array_.push_back(value(path + "[" + std::to_string(v.array_.size()) + "]"));
      } while (accept(','));
      expect(']');
    } else if (c == '"') {
      v.type_ = Json::Type::String;
      v.string_ = str();
    } else if (s_.compare(pos_, 4, "true") == 0) {
      pos_ += 4;
      v.type_ = Json::Type::Bool;
      v.bool_ = true;
    } else if (s_.compare(pos_, 5, "false") == 0) {
      pos_ += 5;
      v.type_ = Json::Type::Bool;
    } else if (s_.compare(pos_, 4, "null") == 0) {
      pos_ += 4;
    } else if (s_.compare(pos_, 3, "NaN") == 0) {  // Python's json.dump writes these
      pos_ += 3;
      v.type_ = Json::Type::Number;
      v.number_ = std::numeric_limits<double>::quiet_NaN();
    } else {
      const char* begin = s_.c_str() + pos_;
      char* end = nullptr;
      v.number_ = std::strtod(begin, &end);
      if (end == begin) fail("a value (object, array, string, number, true, false, null)");
      pos_ += static_cast<std::size_t>(end - begin);
      v.type_ = Json::Type::Number;
    }
    return v;
  }

  std::string source_;
};

Json Json::parse(const std::string& text, const std::string& source) {
  return JsonParser(text, source).document();
}

Json Json::parse_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), file.filename().string());
}

namespace {
[[noreturn]] void type_error(const Json& j, const char* want) {
  throw std::runtime_error(j.path() + " is not " + want);
}
}  // namespace

double Json::number() const {
  if (type_ != Type::Number) type_error(*this, "a number");
  return number_;
}
const std::string& Json::string() const {
  if (type_ != Type::String) type_error(*this, "a string");
  return string_;
}
bool Json::boolean() const {
  if (type_ != Type::Bool) type_error(*this, "true/false");
  return bool_;
}
const std::vector<Json>& Json::array() const {
  if (type_ != Type::Array) type_error(*this, "an array");
  return array_;
}
std::size_t Json::size() const {
  if (type_ == Type::Array) return array_.size();
  if (type_ == Type::Object) return object_.size();
  type_error(*this, "an array or an object");
}
const Json& Json::operator[](std::size_t i) const {
  const auto& a = array();
  if (i >= a.size())
    throw std::runtime_error(path_ + ": index " + std::to_string(i) + " out of range (size " +
                             std::to_string(a.size()) + ")");
  return a[i];
}
const Json& Json::at(const std::string& key) const {
  if (type_ != Type::Object) type_error(*this, "an object");
  auto it = object_.find(key);
  if (it == object_.end()) throw std::runtime_error(path_ + ": no member '" + key + "'");
  return it->second;
}
bool Json::contains(const std::string& key) const {
  return type_ == Type::Object && object_.count(key) > 0;
}
std::vector<std::string> Json::keys() const {
  if (type_ != Type::Object) type_error(*this, "an object");
  std::vector<std::string> k;
  for (const auto& [key, v] : object_) k.push_back(key);
  return k;
}

Eigen::VectorXd Json::vector() const {
  const auto& a = array();
  Eigen::VectorXd v(static_cast<Eigen::Index>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) v[static_cast<Eigen::Index>(i)] = a[i].number();
  return v;
}

Eigen::MatrixXd Json::matrix() const {
  const auto& rows = array();
  if (rows.empty()) return {};
  const std::size_t cols = rows[0].array().size();
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(cols));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i].array();
    if (r.size() != cols)
      throw std::runtime_error(rows[i].path() + " has " + std::to_string(r.size()) +
                               " entries, row 0 has " + std::to_string(cols));
    for (std::size_t j = 0; j < cols; ++j)
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = r[j].number();
  }
  return m;
}

}  // namespace tclvm::test
