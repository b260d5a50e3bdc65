#include "common/backends.h"

#include <exception>

#include "compute/make_backend.h"

namespace tclvm::experiments {

std::unique_ptr<compute::Backend> available_backend(const std::string& spec, std::string& why) {
  try {
    return compute::make_backend(spec);
  } catch (const std::exception& e) {
    why = e.what();
    return nullptr;
  }
}

}  // namespace tclvm::experiments
