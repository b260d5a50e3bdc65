#pragma once
// The container of a .tclvm model file (spec: docs/model-format.md): a versioned list of
// named records, each a float64 or int64 array (up to 2-D, column-major as Eigen stores
// it) or a UTF-8 string, guarded by a CRC-32 of everything after the header. Terms of the
// objective each save their own records under their own prefix, so a new term adds
// records without a new format version.
#include <Eigen/Dense>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace tclvm::model {

inline constexpr std::uint32_t kFormatVersion = 1;
inline constexpr char kMagic[8] = {'T', 'C', 'L', 'V', 'M', 'M', 'D', 'L'};

class Archive {
 public:
  enum class Type : std::uint8_t { Float64 = 1, Int64 = 2, String = 3 };
  struct Record {
    Type type;
    std::int64_t rows = 0, cols = 0;        // arrays; strings: rows = bytes, cols = 1
    std::vector<double> f;                   // column-major
    std::vector<std::int64_t> i;
    std::string s;
  };

  void put(const std::string& name, const Eigen::MatrixXd& m);
  void put(const std::string& name, double v);
  void put_ints(const std::string& name, const std::vector<std::int64_t>& v);
  void put(const std::string& name, std::int64_t v);
  void put(const std::string& name, const std::string& s);
  // A list of labels as one string record, a line each (none may hold a line break; an empty
  // list is the empty string).
  void put_lines(const std::string& name, const std::vector<std::string>& lines);

  bool has(const std::string& name) const { return records_.count(name) != 0; }
  // Each throws tclvm::Error naming the record, the file and what it held instead.
  Eigen::MatrixXd matrix(const std::string& name) const;
  Eigen::VectorXd vector(const std::string& name) const;
  double scalar(const std::string& name) const;
  std::vector<std::int64_t> ints(const std::string& name) const;
  std::int64_t integer(const std::string& name) const;
  std::string string(const std::string& name) const;
  // What put_lines wrote: the string record split at its line breaks.
  std::vector<std::string> lines(const std::string& name) const;
  std::vector<std::string> names() const;
  // Names of the form prefix + "...".
  std::vector<std::string> names_with_prefix(const std::string& prefix) const;

  // Atomic (util/safe_file.h): a unique temporary in the same folder, fsync, rename, so a
  // crash or a second writer never leaves half a model; never replaces a non-regular file.
  void save(const std::string& path) const;
  // What save() writes: the file's bytes (parse() reads them back).
  std::string bytes() const;
  // Throws tclvm::Error on a missing, truncated, corrupt (checksum) or newer-version file,
  // and on a directory or other non-regular file. Records are not checked against each
  // other here: model_validation.h does that.
  static Archive load(const std::string& path);
  // The same from the file's bytes in memory (`source` names them in messages).
  static Archive parse(const std::string& bytes, const std::string& source);

  const std::string& source() const { return source_; }

 private:
  const Record& get(const std::string& name, Type type) const;
  std::map<std::string, Record> records_;
  std::string source_ = "<memory>";
};

std::uint32_t crc32(const unsigned char* data, std::size_t n, std::uint32_t crc = 0);

}  // namespace tclvm::model
