// Output files written to temporaries and renamed (or copied into a device or FIFO) on success; the
// interrupt handler that removes them.
#include "output_files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <system_error>
#include <utility>

#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {
namespace {
namespace fs = std::filesystem;

// Temporaries the signal handler removes: fixed storage, since a handler may not allocate.
constexpr int kMaxPending = 64;
constexpr std::size_t kMaxPath = 4096;
char g_pending[kMaxPending][kMaxPath];
std::atomic<int> g_pending_count{0};
bool g_stderr_is_terminal = false;  // set by InstallInterruptHandler: isatty is not async-signal-safe

void Track(const std::string& path) {
  const int slot = g_pending_count.load();
  if (slot >= kMaxPending || path.size() >= kMaxPath) return;  // still removed by the destructor
  std::memcpy(g_pending[slot], path.c_str(), path.size() + 1);
  g_pending_count.store(slot + 1);
}

void Untrack(const std::string& path) {
  for (int i = 0, n = g_pending_count.load(); i < n; ++i)
    if (path == g_pending[i]) g_pending[i][0] = '\0';
}

extern "C" void OnInterrupt(int signal) {
  for (int i = 0, n = g_pending_count.load(); i < n; ++i)
    if (g_pending[i][0] != '\0' && unlink(g_pending[i]) != 0) rmdir(g_pending[i]);  // files first, then their dirs
  for (int i = 0, n = g_pending_count.load(); i < n; ++i)
    if (g_pending[i][0] != '\0') rmdir(g_pending[i]);
  // On a terminal, first clear the progress line the message would otherwise continue.
  const char clear[] = "\r\033[K";
  if (g_stderr_is_terminal) {
    [[maybe_unused]] const ssize_t cleared = write(STDERR_FILENO, clear, sizeof clear - 1);
  }
  const char message[] = "pushgrasp: error: interrupted; no output file was written or replaced\n";
  [[maybe_unused]] const ssize_t written = write(STDERR_FILENO, message, sizeof message - 1);
  _exit(128 + signal);
}

// Every temporary and staging path handed out, with the user's path it stands for (WithUserPaths).
std::vector<std::pair<std::string, std::string>>& UserPaths() {
  static std::vector<std::pair<std::string, std::string>> paths;
  return paths;
}

// "DIR/.NAME.pushgrasp-PID-N.EXT" for the user's `path`: hidden, unique to this process, the same
// name ending.
std::string TemporaryName(const fs::path& dir, const fs::path& path) {
  static std::atomic<int> counter{0};
  const std::string stem = path.stem().string(), extension = path.extension().string();
  const std::string name = "." + stem + ".pushgrasp-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + extension;
  const std::string temporary = (dir / name).string();
  UserPaths().emplace_back(temporary, path.string());
  return temporary;
}

bool SameFile(const std::string& a, const std::string& b) {
  std::error_code error;
  if (fs::equivalent(a, b, error)) return true;
  return fs::weakly_canonical(a, error) == fs::weakly_canonical(b, error) && !error;
}

// `path` with the symbolic links of its last component followed: the file to replace. Sets
// `*through_proc` if a step is under /proc (/dev/stdout, /dev/fd/N): such a link's text names what a
// descriptor is open on, not a path to rename over.
fs::path FollowLinks(const std::string& what, fs::path path, bool* through_proc) {
  for (int hops = 0; hops < 40; ++hops) {
    if (path.string().rfind("/proc/", 0) == 0) *through_proc = true;
    std::error_code error;
    if (!fs::is_symlink(fs::symlink_status(path, error))) return path;
    const fs::path link = fs::read_symlink(path, error);
    if (error) throw InputError(what + ": cannot read the link: " + error.message());
    path = link.is_absolute() ? link : path.parent_path() / link;
  }
  throw InputError(what + ": too many levels of symbolic links");
}

fs::path DirectoryOf(const fs::path& path) { return path.has_parent_path() ? path.parent_path() : fs::path("."); }

// Writes the whole file `from` into the open descriptor `to`.
bool CopyBytes(const std::string& from, int to) {
  const int in = open(from.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) return false;
  char buffer[1 << 16];
  bool ok = true;
  for (ssize_t n; ok && (n = read(in, buffer, sizeof buffer)) != 0;) {
    if (n < 0) {
      ok = errno == EINTR;
      continue;
    }
    for (ssize_t done = 0; ok && done < n;) {
      const ssize_t written = write(to, buffer + done, static_cast<std::size_t>(n - done));
      if (written > 0) done += written;
      else ok = written < 0 && errno == EINTR;
    }
  }
  const int error = errno;
  close(in);
  errno = error;
  return ok;
}

// A descriptor to write into the device, FIFO or descriptor link `path`. This process's stdout itself
// (--out /dev/stdout) is written at its offset, after what was printed so far, as a shell would.
int OpenToWriteInto(const std::string& path) {
  struct stat target {}, out {};
  if (stat(path.c_str(), &target) == 0 && fstat(STDOUT_FILENO, &out) == 0 && target.st_dev == out.st_dev &&
      target.st_ino == out.st_ino) {
    std::cout.flush();
    std::fflush(stdout);
    return dup(STDOUT_FILENO);
  }
  return open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);  // a FIFO waits for its reader
}

}  // namespace

OutputSet::OutputSet(std::vector<std::string> inputs) {
  for (std::string& input : inputs)
    if (!input.empty()) inputs_.push_back(std::move(input));
}

OutputSet::~OutputSet() {
  if (!committed_) Discard();
}

OutputSet::File OutputSet::Check(const std::string& flag, const std::string& path) const {
  const std::string what = flag + " " + path;
  for (const std::string& input : inputs_)
    if (SameFile(path, input))
      throw InputError(what + ": is an input of this run (" + input + "); choose another output path");
  for (const File& file : files_)
    if (SameFile(path, file.target)) throw InputError(what + ": is already an output of this run");

  File file;
  file.flag = flag;
  file.target = file.destination = path;
  bool through_proc = false;
  const fs::path followed = FollowLinks(what, path, &through_proc);
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) {  // follows every link, also /proc's
    if (errno != ENOENT) throw InputError(what + ": cannot write there: " + std::strerror(errno));
    info.st_mode = 0;  // a new file (or a link to one)
  }
  if (S_ISCHR(info.st_mode) || S_ISFIFO(info.st_mode) || (S_ISREG(info.st_mode) && through_proc)) {
    file.copy_into = true;  // a device, pipe or descriptor: written into like a shell's `>`, never replaced
    if (access(path.c_str(), W_OK) != 0) throw InputError(what + ": cannot write there: " + std::strerror(errno));
    return file;
  }
  file.destination = followed.string();
  const std::string via = file.destination == path ? "" : " (a link to " + file.destination + ")";
  if (S_ISDIR(info.st_mode)) throw InputError(what + via + ": is a directory; give a file path");
  if (info.st_mode != 0 && !S_ISREG(info.st_mode))
    throw InputError(what + via + ": is a block device or a socket, not a file; give a file path");
  // Root may write any file: the mode bits still say whether its owner meant it to be written.
  if (S_ISREG(info.st_mode) && ((info.st_mode & 0222) == 0 || access(file.destination.c_str(), W_OK) != 0))
    throw InputError(what + via + ": is read-only; make it writable (chmod u+w) or choose another path");
  const fs::path parent = fs::path(file.destination).parent_path();
  std::error_code error;
  if (!parent.empty() && !fs::is_directory(parent, error))
    throw InputError(what + via + ": cannot write there: the directory " + parent.string() + " does not exist");
  return file;
}

std::string OutputSet::Add(const std::string& flag, const std::string& path) {
  File file = Check(flag, path);
  std::error_code error;
  fs::path dir = file.copy_into ? fs::temp_directory_path(error) : DirectoryOf(file.destination);
  if (error) dir = "/tmp";
  file.temporary = TemporaryName(dir, path);
  Track(file.temporary);
  // Created now, so that a place where nothing can be written fails before the work.
  const int fd = open(file.temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int reason = errno;
    Untrack(file.temporary);
    throw InputError(flag + " " + path + ": cannot create a file in " + dir.string() + ": " + std::strerror(reason));
  }
  close(fd);
  files_.push_back(std::move(file));
  return files_.back().temporary;
}

std::ostream& OutputSet::Open(const std::string& flag, const std::string& path) {
  const std::string temporary = Add(flag, path);
  auto stream = std::make_unique<std::ofstream>(temporary, std::ios::binary);
  if (!*stream) throw InputError(flag + " " + path + ": cannot create a file there: " + std::strerror(errno));
  files_.back().stream = std::move(stream);
  return *files_.back().stream;
}

fs::path OutputSet::AddDirectory(const std::string& flag, const fs::path& dir, const std::vector<std::string>& names) {
  std::vector<File> files;
  for (const std::string& name : names) files.push_back(Check(flag, (dir / name).string()));
  const fs::path staging = TemporaryName(dir, dir / "staging");
  UserPaths().back().second = dir.string();  // staging/NAME reads as dir/NAME
  std::error_code error;
  if (!fs::create_directory(staging, error))
    throw InputError(flag + " " + dir.string() + ": cannot create a directory there: " + error.message());
  directories_.push_back(staging);
  for (std::size_t i = 0; i < names.size(); ++i) {
    files[i].temporary = (staging / names[i]).string();
    Track(files[i].temporary);
    files_.push_back(std::move(files[i]));
  }
  Track(staging.string());  // after its files: the handler removes files before directories
  return staging;
}

void OutputSet::Commit() {
  for (File& file : files_) {
    if (file.stream) {
      file.stream->close();
      if (!*file.stream) throw WriteError("cannot write " + file.target + ": " + std::strerror(errno));
    }
    std::error_code error;
    if (!fs::is_regular_file(file.temporary, error))
      throw WriteError("cannot write " + file.target + ": its hidden temporary file was removed during the run");
  }
  // Devices and pipes first: they can still fail (a full device, a reader gone) before anything is replaced.
  for (File& file : files_) {
    if (!file.copy_into) continue;
    const int fd = OpenToWriteInto(file.destination);
    const bool copied = fd >= 0 && CopyBytes(file.temporary, fd);
    const int reason = errno;
    if (fd >= 0 && close(fd) != 0 && copied) throw WriteError("cannot write " + file.target + ": " + std::strerror(errno));
    if (!copied) throw WriteError("cannot write " + file.target + ": " + std::strerror(reason));
  }
  for (File& file : files_) {
    std::error_code error;
    if (file.copy_into) {
      fs::remove(file.temporary, error);
    } else {
      fs::rename(file.temporary, file.destination, error);
      if (error) throw WriteError("cannot replace " + file.target + ": " + error.message());
    }
    Untrack(file.temporary);
  }
  for (const fs::path& dir : directories_) {
    std::error_code error;
    fs::remove_all(dir, error);  // empty unless a device took a file's copy
    Untrack(dir.string());
  }
  committed_ = true;
}

void OutputSet::Discard() noexcept {
  for (File& file : files_) {
    if (file.stream) file.stream->close();
    std::error_code error;
    fs::remove(file.temporary, error);
    Untrack(file.temporary);
  }
  for (const fs::path& dir : directories_) {
    std::error_code error;
    fs::remove_all(dir, error);
    Untrack(dir.string());
  }
}

void PrepareOutputDirectory(const std::string& flag, const std::string& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir))
    throw InputError(flag + " " + dir + ": cannot create the directory" + (error ? ": " + error.message() : ""));
  // A directory that exists may still refuse new files (its permissions, a read-only file system).
  const std::string probe = TemporaryName(dir, fs::path(dir) / "probe");
  Track(probe);
  const int fd = open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  const int reason = errno;
  if (fd >= 0) {
    close(fd);
    unlink(probe.c_str());
  }
  Untrack(probe);
  if (fd < 0) throw InputError(flag + " " + dir + ": cannot create files in the directory: " + std::strerror(reason));
}

std::string WithUserPaths(std::string message) {
  auto paths = UserPaths();
  // Longest first: a staging directory's path is a prefix of its files'.
  std::sort(paths.begin(), paths.end(), [](const auto& a, const auto& b) { return a.first.size() > b.first.size(); });
  for (const auto& [temporary, user] : paths)
    for (std::size_t at = message.find(temporary); at != std::string::npos; at = message.find(temporary, at + user.size()))
      message.replace(at, temporary.size(), user);
  return message;
}

void InstallInterruptHandler() {
  g_stderr_is_terminal = isatty(STDERR_FILENO) != 0;
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

void CheckStdout() {
  const int earlier = errno;  // the reason, if the write that failed was the last call to set it
  errno = 0;
  std::cout.flush();
  const bool flushed = std::fflush(stdout) == 0;
  const int reason = errno != 0 ? errno : earlier;
  if (flushed && std::cout && !std::ferror(stdout)) return;
  throw WriteError(std::string("cannot write the result to standard output: ") +
                   (reason != 0 ? std::strerror(reason) : "the write failed"));
}

}  // namespace pushgrasp
