#include "infer/dynamics_choice.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "util/enum_names.h"
#include "util/error.h"

namespace tclvm::infer {

namespace {
constexpr Names<DynamicsCriterion, 2> kCriteria{
    {{DynamicsCriterion::Evidence, "evidence"}, {DynamicsCriterion::Validation, "validation"}}};

// The rehearsal's score under one dynamics: the task's columns hidden from the last
// `hidden` of the complete frames Yc, reconstructed; the RMS error of the hidden entries.
double validation_error(const Predictive& mapping, const DynamicsPredictive& d, const Eigen::MatrixXd& Yc,
                        const std::vector<Index>& task_columns, Index hidden, const Eigen::MatrixXd& candidates,
                        ReconstructionOptions options, bool dynamics_starts) {
  const Index P = Yc.rows(), from = P - hidden;
  const Observed rehearsal = Observed::missing_columns(P, Yc.cols(), task_columns, from);
  const Eigen::MatrixXd Yin = rehearsal.mask.select(Yc, Eigen::MatrixXd::Zero(P, Yc.cols()));
  if (dynamics_starts) options.start_dynamics = &d;
  const Reconstruction r = reconstruct_authors(mapping, d, Yin, rehearsal, candidates, options);
  double e = 0;
  for (Index t = from; t < P; ++t)
    for (Index c : task_columns) e += (r.Y(t, c) - Yc(t, c)) * (r.Y(t, c) - Yc(t, c));
  return std::sqrt(e / static_cast<double>(hidden * static_cast<Index>(task_columns.size())));
}
}  // namespace

std::string to_string(DynamicsCriterion c) { return name_of(kCriteria, c); }
DynamicsCriterion parse_dynamics_criterion(const std::string& text, const std::string& where) {
  return parse_name(kCriteria, text, where);
}

DynamicsChoice choose_dynamics(const Predictive& mapping, const std::vector<DynamicsPredictive>& dynamics,
                               const Eigen::MatrixXd& Y, const Observed& observed,
                               const Eigen::MatrixXd& candidates, const ReconstructionOptions& options,
                               const DynamicsChoiceOptions& co) {
  if (dynamics.empty()) throw Error("choose dynamics: no candidate dynamics given");
  if (observed.rows() != Y.rows() || observed.mask.cols() != Y.cols())
    throw Error("choose dynamics: the mask and Y differ in shape");
  // A column no frame has (a channel absent from the trial's file) does not make every
  // frame incomplete: a frame is complete when it has every column the sequence has.
  const Eigen::Array<bool, 1, Eigen::Dynamic> somewhere = observed.mask.colwise().any().array();
  const Eigen::Array<bool, 1, Eigen::Dynamic> everywhere = observed.mask.colwise().all().array();
  std::vector<Index> rows, task_columns;
  for (Index t = 0; t < Y.rows(); ++t)
    if ((observed.mask.row(t).array() == somewhere).all() && somewhere.any()) rows.push_back(t);
  for (Index c = 0; c < Y.cols(); ++c)
    if (somewhere[c] && !everywhere[c]) task_columns.push_back(c);
  const Index P = static_cast<Index>(rows.size()), T = Y.rows();
  if (P < 2)
    throw Error("choose dynamics: the test sequence has " + std::to_string(P) +
                " complete frame(s); at least two are needed to tell the activities apart");
  DynamicsChoice choice;
  choice.frames = P;
  choice.criterion = task_columns.empty() ? DynamicsCriterion::Evidence : co.criterion;
  const Eigen::MatrixXd Yc = Y(rows, Eigen::all);
  Observed all;
  all.mask = observed.mask(rows, Eigen::all);
  if (choice.criterion == DynamicsCriterion::Validation) {
    // As large a share of the complete frames hidden as the sequence's share of incomplete
    // ones (the protocol's last third: 2/9 of the trial), at least one frame, one kept.
    const Index kept = std::clamp<Index>((P * P + T / 2) / T, 1, P - 1);
    choice.hidden_frames = P - kept;
    for (const auto& d : dynamics)
      choice.validation.push_back(validation_error(mapping, d, Yc, task_columns, choice.hidden_frames, candidates,
                                                   options, co.dynamics_starts));
    choice.chosen = static_cast<std::size_t>(
        std::min_element(choice.validation.begin(), choice.validation.end()) - choice.validation.begin());
    return choice;
  }
  for (const auto& d : dynamics) {
    const Reconstruction r = reconstruct_authors(mapping, d, Yc, all, candidates, options);
    choice.objective.push_back(r.objective);
    choice.evidence.push_back(laplace_negative_log_evidence(mapping, d, options.noise_variance, r.X, Yc, all));
  }
  choice.chosen = static_cast<std::size_t>(
      std::min_element(choice.evidence.begin(), choice.evidence.end()) - choice.evidence.begin());
  return choice;
}

std::string describe(const DynamicsChoice& c, const std::vector<std::string>& activities) {
  const bool evidence = c.criterion == DynamicsCriterion::Evidence;
  const std::vector<double>& score = evidence ? c.evidence : c.validation;
  if (activities.size() != score.size())
    throw Error("dynamics choice: " + std::to_string(activities.size()) + " activity name(s) for " +
                std::to_string(score.size()) + " candidate(s)");
  std::ostringstream s;
  if (evidence)
    s << "-log evidence of its " << c.frames << " complete frames:";
  else
    s << "RMS error of the columns hidden from the last " << c.hidden_frames << " of its " << c.frames
      << " complete frames:";
  for (std::size_t k = 0; k < activities.size(); ++k) {
    s << " " << activities[k] << " " << score[k];
    if (evidence) s << " (optimum " << c.objective[k] << ")";
  }
  return s.str();
}

}  // namespace tclvm::infer
