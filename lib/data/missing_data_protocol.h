#pragma once
// The missing-data experiment (Table 1 of the paper; ../shared/docs/missing-data-protocol.md):
// training trials, one test trial, the column sets removed from the test trial from a
// given frame on, and the normalisation fitted on the training set.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "data/normalisation.h"

namespace tclvm::data {

struct MissingSet {
  std::string name;            // "leg", "body"
  std::string description;     // "right leg (columns 8-14)"
  std::vector<int> columns;    // 0-based columns of the 59-dim vector
};

// The protocol's sets: right leg = 1-based columns 8-14, upper body = 21-50.
std::vector<MissingSet> protocol_missing_sets();

struct MissingDataProtocol {
  std::string source;          // "CMU subject 35 (<dir>)" or "embedded generated gait (seed 35)"
  Dataset training;
  Trial test;
  std::vector<MissingSet> missing_sets;
  // 0-based row of test.Y from which the sets are removed (1-based frame 63 -> 62);
  // rows before it are complete.
  long missing_from = 62;
  Normalisation normalisation; // fitted on training.concatenate().Y

  // Test rows with the parts removed: test.Y.rows() - missing_from.
  long missing_rows() const { return test.Y.rows() - missing_from; }
  // Columns of the 59-dim vector present in every test row (complement of a set).
  std::vector<int> present_columns(const MissingSet& set) const;
};

struct MissingDataOptions {
  int test_trial = 29;                     // CMU: 35_NN; generated: ignored (see below)
  std::optional<long> missing_from_frame;  // 1-based frame of the test's 59-dim sequence; default 63
  bool keep_channels = false;              // keep every trial's Motion (for rendering)
};

// CMU-35: training = the protocol's 31 trials (01-17, 19-26, 28, 30-34) less the test
// trial if it is one of them; test = 35_NN (default 29). tclvm::Error naming the path
// when the folder or a file is missing, and naming the flag value when the trial does
// not exist or the frame lies outside the test sequence.
MissingDataProtocol cmu35_missing_data(const std::filesystem::path& dir, const MissingDataOptions& options = {});

// The protocol on already-built trials (the embedded generated gait and tests): the
// test trial is `test`, the rest train. missing_from_frame as above.
MissingDataProtocol make_missing_data(std::string source, Dataset training, Trial test,
                                      std::optional<long> missing_from_frame = std::nullopt);

}  // namespace tclvm::data
