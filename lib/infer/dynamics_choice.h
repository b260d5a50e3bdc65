#pragma once
// Which activity's dynamics a test sequence follows, decided from its complete frames (a
// frame is complete when it has every column the sequence has anywhere: a column absent
// from every frame does not count). Two criteria:
//  - evidence (the default): the authors' procedure on the complete frames alone under each
//    dynamics, and the evidence of those frames under each (Laplace,
//    laplace_negative_log_evidence). The highest evidence wins -- not the lowest optimum: a
//    dynamics with tiny noise lets the optimised trajectory follow it exactly and scores a
//    high density for any sequence; the evidence charges that through the curvature |H|.
//  - validation (beyond the paper): the task rehearsed on the complete frames. The columns
//    the sequence lacks somewhere are hidden from its last complete frames (as large a share
//    of them as the sequence's share of incomplete frames), the authors' procedure
//    reconstructs them under each dynamics, and the dynamics whose prediction is nearest the
//    hidden values (squared error in the units the mapping is given in) wins.
// Why validation: the evidence asks which dynamics makes the complete frames most probable.
// When one candidate is nearly noiseless (CMU-35's walks: a white variance of 6e-18 after
// the dynamics fit) and another is not (the runs' 0.0063 with inducing points per
// activity), the near-noiseless one's density outweighs how well either explains the
// motion, and 9 of the 10 held-out runs took the walk's dynamics. Validation asks what the
// reconstruction itself has to answer: which dynamics predicts the missing part best.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "infer/reconstruct.h"

namespace tclvm::infer {

enum class DynamicsCriterion { Evidence, Validation };
std::string to_string(DynamicsCriterion c);  // "evidence" | "validation"
// tclvm::Error "<where> '<text>': accepted evidence, validation" for other text; where names
// the flag or keyword.
DynamicsCriterion parse_dynamics_criterion(const std::string& text, const std::string& where);

struct DynamicsChoiceOptions {
  DynamicsCriterion criterion = DynamicsCriterion::Evidence;
  // Validation's reconstructions start on the path of inducing points under each candidate's
  // dynamics (ReconstructionOptions::start_dynamics), as the reconstruction it rehearses will.
  bool dynamics_starts = false;
};

struct DynamicsChoice {
  std::size_t chosen = 0;
  DynamicsCriterion criterion = DynamicsCriterion::Evidence;  // what decided
  std::vector<double> objective;   // per candidate: the optimum of the authors' objective on the complete frames; evidence only
  std::vector<double> evidence;    // per candidate: -log evidence (Laplace); evidence only
  std::vector<double> validation;  // per candidate: RMS error of the hidden entries; validation only
  Index frames = 0;                // complete frames used
  Index hidden_frames = 0;         // validation: the last complete frames whose columns were hidden
};

// Needs at least two complete frames. Validation needs a column the sequence lacks
// somewhere; a sequence that lacks none is decided by the evidence (nothing is
// reconstructed, so nothing is rehearsed).
DynamicsChoice choose_dynamics(const Predictive& mapping, const std::vector<DynamicsPredictive>& dynamics,
                               const Eigen::MatrixXd& Y, const Observed& observed,
                               const Eigen::MatrixXd& candidates, const ReconstructionOptions& options,
                               const DynamicsChoiceOptions& choice_options = {});

// What decided, for a log line: "-log evidence of its 40 complete frames: walk 817.7 (optimum
// 790.1) run 1117" or "RMS error of the columns hidden from the last 9 of its 40 complete
// frames: walk 0.21 run 0.18"; `activities` names the candidates in the choice's order.
std::string describe(const DynamicsChoice& choice, const std::vector<std::string>& activities);

}  // namespace tclvm::infer
