#pragma once
// A tiny JSON reader for the test oracles (objects, arrays, numbers, strings, true/false/null).
// Errors throw std::runtime_error naming the file, the line and what was expected.
#include <Eigen/Dense>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace tclvm::test {

class Json {
 public:
  enum class Type { Null, Bool, Number, String, Array, Object };

  static Json parse(const std::string& text, const std::string& source = "<string>");
  static Json parse_file(const std::filesystem::path& file);

  Type type() const { return type_; }
  bool is_number() const { return type_ == Type::Number; }
  bool is_array() const { return type_ == Type::Array; }
  bool is_object() const { return type_ == Type::Object; }

  double number() const;
  const std::string& string() const;
  bool boolean() const;
  const std::vector<Json>& array() const;
  std::size_t size() const;                         // array or object
  const Json& operator[](std::size_t i) const;      // array element
  const Json& at(const std::string& key) const;     // object member; throws naming the key
  bool contains(const std::string& key) const;
  std::vector<std::string> keys() const;

  // A flat list of numbers as a vector; a list of equal-length lists as a matrix (row-major
  // in the file, so row i of the matrix is list i).
  Eigen::VectorXd vector() const;
  Eigen::MatrixXd matrix() const;

  // Where this value came from ("rbfKern.json: .gradX_block.value"), for messages.
  const std::string& path() const { return path_; }

 private:
  friend class JsonParser;
  Type type_ = Type::Null;
  double number_ = 0;
  bool bool_ = false;
  std::string string_;
  std::vector<Json> array_;
  std::map<std::string, Json> object_;
  std::string path_;
};

}  // namespace tclvm::test
