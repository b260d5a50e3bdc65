// Where tclvm train starts from (train_start.h).
#include "train_start.h"

#include <cstdio>
#include <optional>

#include "data/activities.h"
#include "data/heading_frame.h"
#include "train_data.h"
#include "util/error.h"

namespace tclvm::cli {

TrainStart resume_training(const TrainFlags& f, compute::Backend& backend) {
  TrainStart s;
  s.model = model::LatentVariableModel::load(backend, f.resume);
  const model::LatentVariableModel& m = *s.model;
  check_resume_flags(f, m);
  const long iterations = f.cfg.iterations;
  if (iterations <= m.training.iterations)
    throw Error("--iterations " + std::to_string(iterations) + " is the total to reach, and " + f.resume +
                " has done " + std::to_string(m.training.iterations) + " already: ask for more than " +
                std::to_string(m.training.iterations) + " to continue (nothing was changed)");
  s.resumed_objective = m.training.objective;
  s.resumed_iterations = m.training.iterations;
  std::printf("resuming %s at iteration %ld (objective %.6f)\n", f.resume.c_str(),
              static_cast<long>(m.training.iterations), m.training.objective);
  if (m.training.segment_length != f.cfg.segment_length())
    std::fprintf(stderr,
                 "note: the run was made in segments of %ld iterations, this one uses %ld (--checkpoint-every %ld); "
                 "it continues correctly but not bit for bit as the uninterrupted run would have\n",
                 static_cast<long>(m.training.segment_length), f.cfg.segment_length(),
                 static_cast<long>(f.cfg.checkpoint_every));
  return s;
}

TrainStart start_training(const TrainFlags& f, compute::Backend& backend, TrainRanks* ranks) {
  std::string source;
  const model::PoseFrame frame = model::parse_pose_frame(f.pose_frame, "--pose-frame");
  data::Dataset ds = load_training_data(f.data, f.asf, source, ranks, frame == model::PoseFrame::Heading);
  // Each trial from its own start heading, before the normalisation sees the rows (over MPI
  // each rank turns its own trials).
  if (frame == model::PoseFrame::Heading) data::to_heading_frame(ds);
  const std::string bvh_hierarchy = ds.bvh_hierarchy;  // BVH files: the rows' hierarchy
  // Over MPI ranks each rank normalises its own trials with the statistics of all of
  // them (summed over the ranks, not gathered), and rank 0 gathers the normalised trials.
  std::optional<data::Normalisation> norm;
  if (ranks) {
    norm = ranks->normalise(ds);
    ds = ranks->gather(std::move(ds));
    if (!ranks->root()) return {};
  }
  if (!f.activities.empty()) {
    const auto absent = data::apply_activity_map(ds, data::parse_activity_map(f.activities));
    if (!absent.empty()) {
      std::string list;
      for (int n : absent) list += ' ' + std::to_string(n);
      std::printf("note: --activities labels trials not in the data (ignored):%s\n", list.c_str());
    }
  }
  const data::Sequences seqs = ds.concatenate();
  const Eigen::MatrixXd& Y = seqs.Y;
  const std::vector<Eigen::Index> lengths = seqs.lengths();
  TrainStart s;
  s.model = norm ? f.cfg.build_normalised(backend, Y, *norm, lengths, seqs.activities, frame)
               : f.cfg.build(backend, Y, lengths, seqs.activities, frame);
  if (!bvh_hierarchy.empty()) s.model->set_bvh_hierarchy(bvh_hierarchy);
  std::printf("data: %s, %ld frames x %ld dims, %zu trials%s\n", source.c_str(), static_cast<long>(Y.rows()),
              static_cast<long>(Y.cols()), ds.trials.size(),
              frame == model::PoseFrame::Heading ? " (poses in the heading frame)" : "");
  return s;
}

}  // namespace tclvm::cli
