#include "compute/fitc_passes.h"

#include <cstdlib>
#include <sstream>
#include <string>

#include "compute/backend.h"
#include "util/error.h"

namespace tclvm::compute {

FitcTuningWords fitc_tuning_words() {
  FitcTuningWords t;
  const char* env = std::getenv("TCLVM_FITC_TUNING");
  if (!env || !*env) return t;
  std::istringstream ss(env);
  std::string word;
  while (ss >> word) {
    const auto eq = word.find('=');
    const std::string key = word.substr(0, eq), value = eq == std::string::npos ? "" : word.substr(eq + 1);
    if (value.empty() || value.size() > 9 || value.find_first_not_of("0123456789") != std::string::npos)
      throw Error("TCLVM_FITC_TUNING: expected NAME=VALUE with a non-negative integer, got '" + word +
                  "' (names: rows, items, local, fused)");
    const int v = std::stoi(value);
    if (key == "rows" && v >= 8 && v % 8 == 0) t.rows = v;
    else if (key == "items" && v >= 1) t.items = v;
    else if (key == "local" && v >= 1) t.local = v;
    else if (key == "fused" && v <= 1) t.fused = v == 1;
    else
      throw Error("TCLVM_FITC_TUNING: '" + word +
                  "' is not valid (rows: a multiple of 8; items, local: >= 1; fused: 0 or 1)");
  }
  return t;
}

namespace {
std::string dims(const FitcPassShape& s) {
  return "N " + std::to_string(s.N) + ", M " + std::to_string(s.M) + ", D " + std::to_string(s.D) + ", q " +
         std::to_string(s.q);
}
}  // namespace

void FitcPassShape::check_outputs(const Eigen::MatrixXd& Y) const {
  if (Y.rows() != N || Y.cols() != D)
    throw Error("fused FITC passes: outputs are " + std::to_string(Y.rows()) + "x" + std::to_string(Y.cols()) +
                ", expected " + std::to_string(N) + "x" + std::to_string(D));
}

void FitcPassShape::check_statistics(const DeviceMatrix& X, const DeviceMatrix& Z, const FitcCrossForm& k,
                                     const Eigen::MatrixXd& Linv, const DeviceMatrix& dKff) const {
  if (X.rows() != N || X.cols() != q || Z.rows() != M || Z.cols() != q || Linv.rows() != M || Linv.cols() != M ||
      k.w.size() != q || dKff.rows() != N)
    throw Error("fused FITC statistics: shapes do not match the passes (" + dims(*this) + ")");
}

void FitcPassShape::check_gradient(const Eigen::MatrixXd& Ainv, const Eigen::MatrixXd& c,
                                   const Eigen::MatrixXd& Valpha, const DeviceMatrix& dX, const DeviceMatrix& g,
                                   const DeviceMatrix* dY) const {
  if (Ainv.rows() != M || Ainv.cols() != M || c.rows() != M || c.cols() != D || Valpha.rows() != M ||
      Valpha.cols() != D || dX.rows() != N || dX.cols() != q || g.rows() != N ||
      (dY && (dY->rows() != N || dY->cols() != D)))
    throw Error("fused FITC gradient: shapes do not match the passes (" + dims(*this) + ")");
}

}  // namespace tclvm::compute
