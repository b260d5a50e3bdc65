#pragma once
// Writing files so that no reader ever sees half of one and no writer loses another's:
// a unique temporary file in the same folder, fsync of the file, rename over the target,
// fsync of the folder; the temporary is removed on any failure. And an advisory lock that
// a long job (a training) holds on its output for as long as it runs.
#include <string>
#include <string_view>

namespace tclvm {

// Replaces `path` with `content` atomically. tclvm::Error naming the path (and `what`,
// e.g. "model file") when the folder is missing, the target is not a regular file (a
// device, a directory: never replaced), or a write / fsync / rename fails.
void write_file_atomically(const std::string& path, std::string_view content, const char* what);

// Checks, before any long work, that `path` can be written by write_file_atomically: its
// folder exists and is writable, and it is absent or a regular file. tclvm::Error naming
// `flag` (e.g. "--out") and the path otherwise.
void check_writable_output(const std::string& path, const std::string& flag);

// Creates the folder `path` (and its parents) for a command's outputs; nothing when it is one
// already. tclvm::Error naming `flag` (e.g. "--out") and the path when it, or a parent, is a
// file, or the folder cannot be made (std::filesystem's own error named neither).
void create_output_folder(const std::string& path, const std::string& flag);

// An exclusive advisory lock (flock) on `path + ".lock"`, held while the object lives, so
// two jobs writing the same output refuse rather than race. The lock file is removed on
// release. tclvm::Error naming the path when another process holds it.
class OutputLock {
 public:
  explicit OutputLock(const std::string& path);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string lock_path_;
  int fd_ = -1;
};

}  // namespace tclvm
