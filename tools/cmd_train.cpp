// tclvm train: fits the GP-LVM (FITC or exact) with L-BFGS and writes a model file.
// The steps live beside it: train_flags (read and check the flags), train_start (resume
// or build from --data, train_data), train_describe (the lines about the model), train_fit
// (gradient check, L-BFGS, the model file); train_ranks is what differs under mpirun.
#include <cstdio>
#include <memory>
#include <optional>

#include "commands.h"
#include "compute/make_backend.h"
#include "model/device_choice.h"
#include "train_describe.h"
#include "train_fit.h"
#include "train_flags.h"
#include "optimise/signal_guard.h"
#include "train_ranks.h"
#include "train_start.h"
#include "util/safe_file.h"

namespace tclvm::cli {

namespace {
// A rank other than 0: its share of every evaluation rank 0 asks for, until training ends.
int serve_as_rank(TrainRanks& ranks, compute::Backend& backend) {
  // Ctrl-C in a terminal reaches mpirun (each rank has a process group of its own), and
  // mpirun sends SIGTERM on to every rank for a SIGINT or SIGTERM it gets (then kills them
  // after odls_base_sigkill_timeout). Only rank 0 acts on it:
  // its L-BFGS stops, it writes the model, then it lets this rank go. Were this rank to
  // die of the signal, rank 0 would be left without its rows and the model unwritten.
  const optimise::SignalGuard only_rank_0_stops;
  ranks.attach(backend, nullptr);
  ranks.serve();
  ranks.report_timing();
  return 0;
}
}  // namespace

int run_train(const Args& args) {
  TrainFlags f;
  if (auto stop = parse_train_flags(args, f)) return *stop;
  // Under `mpirun -np P` every rank runs this command (train_ranks.h); rank 0 writes.
  std::unique_ptr<TrainRanks> ranks;
  if (launched_with_several_ranks()) ranks = std::make_unique<TrainRanks>();
  // --device auto (the default) starts on the CPU backend and moves the model, once built,
  // to the device that evaluates it faster (model/device_choice.h); every MPI rank uses
  // the device it is given, so under mpirun auto is the CPU backend.
  if (ranks && model::resolve_device_spec(f.device) == "auto") f.device = "cpu";
  auto backend = model::make_backend_for_model(f.device);
  if (ranks && !ranks->root() && !f.resume.empty()) return serve_as_rank(*ranks, *backend);
  // Before any data is read or any iteration runs: a training whose result cannot be
  // written is not started, and a second training on the same --out refuses.
  std::optional<OutputLock> lock;
  if (!ranks || ranks->root()) {
    check_writable_output(f.out, "--out");
    lock.emplace(f.out);
  }
  TrainStart start = f.resume.empty() ? start_training(f, *backend, ranks.get()) : resume_training(f, *backend);
  if (!start.model) return serve_as_rank(*ranks, *backend);
  if (const auto placed = model::place_on_fastest_device(f.device, backend, start.model); placed.automatic)
    std::printf("device: %s\n", placed.reason.c_str());
  model::LatentVariableModel& m = *start.model;
  print_model(m, *backend);
  if (ranks) share_rows(*ranks, *backend, m);
  print_structure(m);
  const optimise::Summary s = fit(m, f, ranks.get());
  return save_result(m, s, f, start);
}

}  // namespace tclvm::cli
