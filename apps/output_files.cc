// Output files written to temporaries and renamed on success; the interrupt handler that removes them.
#include "output_files.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <system_error>

#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {
namespace {
namespace fs = std::filesystem;

// Temporaries the signal handler removes: fixed storage, since a handler may not allocate.
constexpr int kMaxPending = 64;
constexpr std::size_t kMaxPath = 4096;
char g_pending[kMaxPending][kMaxPath];
std::atomic<int> g_pending_count{0};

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
  const char message[] = "\npushgrasp: error: interrupted; no output file was written or replaced\n";
  [[maybe_unused]] const ssize_t written = write(STDERR_FILENO, message, sizeof message - 1);
  _exit(128 + signal);
}

// "DIR/.NAME.pushgrasp-PID-N.tmp.EXT"-like: hidden, unique to this process, same name ending.
std::string TemporaryName(const fs::path& target) {
  static std::atomic<int> counter{0};
  const std::string stem = target.stem().string(), extension = target.extension().string();
  const std::string name = "." + stem + ".pushgrasp-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + extension;
  return (target.parent_path() / name).string();
}

bool SameFile(const std::string& a, const std::string& b) {
  std::error_code error;
  if (fs::equivalent(a, b, error)) return true;
  return fs::weakly_canonical(a, error) == fs::weakly_canonical(b, error) && !error;
}

}  // namespace

OutputSet::OutputSet(std::vector<std::string> inputs) {
  for (std::string& input : inputs)
    if (!input.empty()) inputs_.push_back(std::move(input));
}

OutputSet::~OutputSet() {
  if (!committed_) Discard();
}

void OutputSet::Refuse(const std::string& flag, const std::string& path) const {
  for (const std::string& input : inputs_)
    if (SameFile(path, input))
      throw InputError(flag + " " + path + ": is an input of this run (" + input + "); choose another output path");
  for (const File& file : files_)
    if (SameFile(path, file.target)) throw InputError(flag + " " + path + ": is already an output of this run");
  const fs::path parent = fs::path(path).parent_path();
  std::error_code error;
  if (!parent.empty() && !fs::is_directory(parent, error))
    throw InputError(flag + " " + path + ": cannot write there: the directory " + parent.string() + " does not exist");
  if (fs::is_directory(path, error)) throw InputError(flag + " " + path + ": is a directory; give a file path");
}

std::string OutputSet::Add(const std::string& flag, const std::string& path) {
  Refuse(flag, path);
  File file{flag, path, TemporaryName(path), nullptr};
  Track(file.temporary);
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
  const fs::path staging = TemporaryName(dir / "staging");
  std::error_code error;
  if (!fs::create_directory(staging, error))
    throw InputError(flag + " " + dir.string() + ": cannot create a directory there: " + error.message());
  directories_.push_back(staging);
  for (const std::string& name : names) {
    Refuse(flag, (dir / name).string());
    files_.push_back({flag, (dir / name).string(), (staging / name).string(), nullptr});
    Track(files_.back().temporary);
  }
  Track(staging.string());  // after its files: the handler removes files before directories
  return staging;
}

void OutputSet::Commit() {
  for (File& file : files_) {
    if (file.stream) {
      file.stream->close();
      if (!*file.stream) throw std::runtime_error("cannot write " + file.target + ": " + std::strerror(errno));
    }
    std::error_code error;
    if (!fs::is_regular_file(file.temporary, error))
      throw std::runtime_error("cannot write " + file.target + ": its temporary file " + file.temporary + " is missing");
  }
  for (File& file : files_) {
    std::error_code error;
    fs::rename(file.temporary, file.target, error);
    if (error) throw std::runtime_error("cannot replace " + file.target + ": " + error.message());
    Untrack(file.temporary);
  }
  for (const fs::path& dir : directories_) {
    std::error_code error;
    fs::remove(dir, error);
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

void InstallInterruptHandler() {
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

void CheckStdout() {
  std::cout.flush();
  const bool lost = !std::cout || std::fflush(stdout) != 0 || std::ferror(stdout);
  if (lost) throw std::runtime_error(std::string("cannot write to standard output: ") + std::strerror(errno));
}

}  // namespace pushgrasp
