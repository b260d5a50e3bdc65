#pragma once
// What the covariances share besides their base class: argument checks (inputs with the
// right number of columns and no NaN/inf, output blocks of the right shape, hyperparameters
// that are positive) and one block helper.
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <utility>
#include <string>
#include <vector>

#include "covariance/covariance.h"
#include "util/parameters.h"

namespace tclvm::covariance {

// X has `dim` columns and only finite entries. `who` is "rbf.cross", `arg` is "X".
void check_input(Backend& b, const std::string& who, const char* arg, const DeviceMatrix& X,
                 Index dim);
// How many finiteness checks of inputs (one device reduction each) have run in this process:
// a test counts the checks one model evaluation makes (each public block or gradient call
// checks its inputs once, however many parts its covariance has; within CheckedInputs, each
// input once in all).
std::uint64_t input_checks_run();
// While one lives, check_input on this thread takes the matrices it names as checked: it
// checks them (shape aside) once, here, instead of at every covariance call of a likelihood
// evaluation that passes them on unchanged (each check is a device round trip; these are
// checked in one, Backend::all_finite_each). The matrices must not change while it lives.
// `who` names the caller in the error (the first non-finite input in the list's order).
class CheckedInputs {
 public:
  // Now: checked here (one device round trip). Later: the check is queued here and answered
  // by confirm(), which the caller must call before it reads back anything computed from the
  // inputs (FitcLikelihood calls it right after K_uu's download: the answer comes with that
  // wait instead of a round trip of its own). The inputs count as checked from here on.
  enum class Answer { Now, Later };
  CheckedInputs(Backend& b, const std::string& who, std::initializer_list<std::pair<const char*, const DeviceMatrix*>> inputs,
                Answer when = Answer::Now);
  ~CheckedInputs();
  CheckedInputs(const CheckedInputs&) = delete;
  CheckedInputs& operator=(const CheckedInputs&) = delete;
  // Throws tclvm::Error naming the first non-finite input (Later; a no-op after Now or a
  // second call).
  void confirm();

 private:
  std::size_t outer_;  // how many matrices were trusted before this scope
  std::string who_;
  std::vector<std::pair<const char*, const DeviceMatrix*>> todo_;  // checked, in order
  std::unique_ptr<Backend::FiniteCheck> pending_;
};
// M is rows x cols.
void check_block(const std::string& who, const char* arg, const DeviceMatrix& M, Index rows,
                 Index cols);
// dparams has the covariance's num_params() entries.
void check_dparams(const std::string& who, Eigen::Ref<Eigen::VectorXd> dparams, Index n);
// The arguments of the gradient contractions: inputs (dim columns, finite), G the block's
// shape, dX/dZ (when given) the inputs' shapes, dparams n entries.
void check_cross_gradient_args(Backend& b, const std::string& who, const DeviceMatrix& X, const DeviceMatrix& Z,
                               const DeviceMatrix& G, const DeviceMatrix* dX, const DeviceMatrix* dZ,
                               Eigen::Ref<Eigen::VectorXd> dparams, Index dim, Index n);
void check_square_gradient_args(Backend& b, const std::string& who, const DeviceMatrix& X, const DeviceMatrix& G,
                                const DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams, Index dim, Index n);
void check_diag_gradient_args(Backend& b, const std::string& who, const DeviceMatrix& X, const DeviceMatrix& g,
                              const DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams, Index dim, Index n);
// A natural-unit hyperparameter given by a user: positive and finite.
double require_positive(const std::string& who, const std::string& param, double value);
// exp(log_value), which must be positive and finite (no underflow to 0 or overflow).
double positive_from_log(const std::string& who, const std::string& param, double log_value);
// d = scale * (|a_i|^2 per row of A): the diagonal of scale * A A^T, which the linear kernel
// (A = X) and the transition similarity (A = its features) both are.
void scaled_row_norms(Backend& b, const DeviceMatrix& A, double scale, DeviceMatrix& d);

}  // namespace tclvm::covariance
