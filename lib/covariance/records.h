#pragma once
// Named records a covariance saves itself into and is loaded back from. A model file's
// Archive (lib/model, a layer above) provides both through model/archive_records.h; the
// covariances see only these two interfaces, so the layers still point one way.
#include <Eigen/Dense>
#include <cstdint>
#include <string>

namespace tclvm::covariance {

class RecordWriter {
 public:
  virtual ~RecordWriter() = default;
  virtual void put(const std::string& name, const Eigen::MatrixXd& values) = 0;
  virtual void put(const std::string& name, std::int64_t value) = 0;
  virtual void put(const std::string& name, const std::string& text) = 0;
};

// Each getter throws naming the source and the record when it is missing or of another type.
class RecordReader {
 public:
  virtual ~RecordReader() = default;
  virtual bool has(const std::string& name) const = 0;
  virtual Eigen::VectorXd vector(const std::string& name) const = 0;
  virtual std::int64_t integer(const std::string& name) const = 0;
  virtual std::string string(const std::string& name) const = 0;
  // The file the records come from, for error messages.
  virtual std::string source() const = 0;
};

}  // namespace tclvm::covariance
