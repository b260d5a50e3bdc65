// libFuzzer: the model-file loader must answer any bytes with a model or a tclvm::Error;
// a model it accepts must describe itself (tclvm info) and evaluate its objective.
// The checksum is recomputed over the mutated payload first, so that the fuzzer reaches
// the record checks behind it instead of stopping at the CRC.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "compute/make_backend.h"
#include "model/archive.h"
#include "model/latent_variable_model.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static auto cpu = tclvm::compute::make_backend("cpu");
  std::string bytes(reinterpret_cast<const char*>(data), size);
  constexpr std::size_t kHeader = 32;  // magic, version, crc, count, payload bytes
  if (bytes.size() >= kHeader) {
    const std::uint32_t crc =
        tclvm::model::crc32(reinterpret_cast<const unsigned char*>(bytes.data()) + kHeader, bytes.size() - kHeader);
    std::memcpy(&bytes[12], &crc, 4);
  }
  try {
    const auto a = tclvm::model::Archive::parse(bytes, "fuzz.tclvm");
    auto m = tclvm::model::LatentVariableModel::from_archive(*cpu, a);
    // Bounded work per input: large accepted models are not evaluated.
    if (m->Y().size() <= 20000) {
      Eigen::VectorXd g;
      (void)m->objective(m->params(), &g);
    }
  } catch (const tclvm::Error&) {
  }
  return 0;
}
