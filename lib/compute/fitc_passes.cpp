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

void FitcPassShape::check_statistics(const FitcStatisticsArgs& a) const {
  if (a.X.rows() != N || a.X.cols() != q || a.Z.rows() != M || a.Z.cols() != q || a.Linv.rows() != M ||
      a.Linv.cols() != M || a.k.w.size() != q || a.dKff.rows() != N)
    throw Error("fused FITC statistics: shapes do not match the passes (" + dims(*this) + ")");
}

void FitcPassShape::check_gradient(const FitcGradientArgs& a) const {
  if (a.Ainv.rows() != M || a.Ainv.cols() != M || a.c.rows() != M || a.c.cols() != D || a.Valpha.rows() != M ||
      a.Valpha.cols() != D || a.dX.rows() != N || a.dX.cols() != q || a.g.rows() != N ||
      (a.dY && (a.dY->rows() != N || a.dY->cols() != D)))
    throw Error("fused FITC gradient: shapes do not match the passes (" + dims(*this) + ")");
}

void FitcPasses::set_outputs(const Eigen::MatrixXd& Y) {
  shape_.check_outputs(Y);
  do_set_outputs(Y);
}

FitcPassStatistics FitcPasses::statistics(const FitcStatisticsArgs& a) {
  shape_.check_statistics(a);
  last_.emplace(a);
  return do_statistics(a);
}

FitcPassGradient FitcPasses::gradient(const FitcGradientArgs& a) {
  if (!last_) throw Error("fused FITC gradient: run statistics() first");
  shape_.check_gradient(a);
  return do_gradient(*last_, a);
}

}  // namespace tclvm::compute
