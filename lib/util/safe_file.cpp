#include "util/safe_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>

#include "util/error.h"

namespace tclvm {

namespace fs = std::filesystem;

namespace {
std::string folder_of(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

std::string errno_text() { return std::strerror(errno); }

// Absent, or a regular file (after symlinks); anything else is refused, never replaced
// (as root, `--out /dev/full` once renamed a model over the device node).
void check_target(const std::string& path, const std::string& who) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return;
    throw Error(who + " '" + path + "': " + errno_text());
  }
  if (S_ISDIR(st.st_mode)) throw Error(who + " '" + path + "' is a directory, expected a file name");
  if (!S_ISREG(st.st_mode))
    throw Error(who + " '" + path + "' exists and is not a regular file (a device, pipe or socket): refusing to replace it");
}

void check_folder(const std::string& path, const std::string& who) {
  const std::string folder = folder_of(path);
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw Error(who + " '" + path + "': the folder '" + folder + "' does not exist");
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw Error(who + " '" + path + "': the folder '" + folder + "' is not writable (" + errno_text() + ")");
}

void fsync_folder(const std::string& folder) {
  const int d = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (d < 0) return;  // the rename happened; a folder we cannot open cannot be synced either
  ::fsync(d);
  ::close(d);
}

// Unique within the folder: pid, a per-process counter and the clock.
std::string temporary_name(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  const fs::path p(path);
  const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
  return (p.parent_path() / ("." + p.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                             std::to_string(counter++) + "." + std::to_string(now)))
      .string();
}
}  // namespace

void check_writable_output(const std::string& path, const std::string& flag) {
  if (path.empty()) throw Error(flag + ": empty file name");
  check_target(path, flag);
  check_folder(path, flag);
}

void create_output_folder(const std::string& path, const std::string& flag) {
  if (path.empty()) throw Error(flag + ": empty folder name");
  std::error_code ec;
  const fs::path target = fs::absolute(path, ec);
  // The deepest part of the path that exists must be a folder: a file there cannot hold one.
  for (fs::path p = target; !p.empty(); p = p.parent_path()) {
    const auto st = fs::status(p, ec);
    if (fs::exists(st)) {
      if (!fs::is_directory(st))
        throw Error(flag + " " + path + ": " + (p == target ? std::string("is a file") : "'" + p.string() + "' is a file") +
                    ", not a folder (the outputs go into a folder)");
      break;
    }
    if (p == p.parent_path()) break;
  }
  fs::create_directories(path, ec);
  if (ec) throw Error(flag + " " + path + ": cannot create the folder: " + ec.message());
}

void write_file_atomically(const std::string& path, std::string_view content, const char* what) {
  const std::string who = std::string(what);
  check_target(path, who);
  check_folder(path, who);
  const std::string tmp = temporary_name(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) throw Error(who + " '" + path + "': cannot create the temporary file '" + tmp + "': " + errno_text());
  const auto fail = [&](const std::string& step) {
    const std::string why = errno_text();
    ::close(fd);
    ::unlink(tmp.c_str());  // a partial temporary never stays behind (disk full)
    throw Error(who + " '" + path + "': " + step + " failed: " + why);
  };
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("writing " + std::to_string(content.size()) + " bytes");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) fail("fsync");
  if (::close(fd) != 0) {
    const std::string why = errno_text();
    ::unlink(tmp.c_str());
    throw Error(who + " '" + path + "': closing the temporary file failed: " + why);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlink(tmp.c_str());
    throw Error(who + " '" + path + "': cannot rename '" + tmp + "' into place: " + why);
  }
  fsync_folder(folder_of(path));
}

OutputLock::OutputLock(const std::string& path) : lock_path_(path + ".lock") {
  // Lock, then check that the locked file is still the one at the path: a holder removes
  // it on release, and a lock on a removed file protects nothing.
  for (int attempt = 0; attempt < 100; ++attempt) {
    fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd_ < 0) throw Error("cannot create the lock file '" + lock_path_ + "': " + errno_text());
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const bool busy = errno == EWOULDBLOCK;
      const std::string why = errno_text();
      ::close(fd_);
      fd_ = -1;
      if (busy)
        throw Error("'" + path + "' is being written by another process (it holds '" + lock_path_ +
                    "'); choose another output or wait for it to finish");
      throw Error("cannot lock '" + lock_path_ + "': " + why);
    }
    struct stat held {}, now {};
    if (::fstat(fd_, &held) == 0 && ::stat(lock_path_.c_str(), &now) == 0 && held.st_ino == now.st_ino &&
        held.st_dev == now.st_dev)
      return;
    ::close(fd_);
    fd_ = -1;
  }
  throw Error("cannot lock '" + lock_path_ + "': it keeps being replaced");
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(lock_path_.c_str());  // while still holding it: the next locker re-checks the inode
  ::close(fd_);
}

}  // namespace tclvm
