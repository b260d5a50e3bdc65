#pragma once
// A model file's Archive as the covariance layer's RecordWriter / RecordReader, so that a
// covariance saves itself into a model file (Covariance::save) and loads through the
// registry (covariance::load_covariance).
#include "covariance/records.h"
#include "model/archive.h"

namespace tclvm::model {

class ArchiveWriter final : public covariance::RecordWriter {
 public:
  explicit ArchiveWriter(Archive& a) : a_(a) {}
  void put(const std::string& name, const Eigen::MatrixXd& values) override { a_.put(name, values); }
  void put(const std::string& name, std::int64_t value) override { a_.put(name, value); }
  void put(const std::string& name, const std::string& text) override { a_.put(name, text); }

 private:
  Archive& a_;
};

class ArchiveReader final : public covariance::RecordReader {
 public:
  explicit ArchiveReader(const Archive& a) : a_(a) {}
  bool has(const std::string& name) const override { return a_.has(name); }
  Eigen::VectorXd vector(const std::string& name) const override { return a_.vector(name); }
  std::int64_t integer(const std::string& name) const override { return a_.integer(name); }
  std::string string(const std::string& name) const override { return a_.string(name); }
  std::string source() const override { return a_.source(); }

 private:
  const Archive& a_;
};

}  // namespace tclvm::model
