// A run's output files, written whole or not at all: each goes to a temporary file in its target's
// directory (the same name ending, so that writers still see .png or .svg) and all are renamed over
// their targets together at Commit, after every stream was closed and checked. An interrupted or
// failed run leaves the old set untouched (the temporaries are removed, also on SIGINT), and two
// runs into one directory never interleave bytes in one file.
#pragma once

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace pushgrasp {

class OutputSet {
 public:
  // `inputs`: the files the run read (empty strings are ignored); an output equal to one is refused.
  explicit OutputSet(std::vector<std::string> inputs);
  ~OutputSet();  // removes the temporaries unless committed
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // Registers `path` (named by `flag` in messages) as an output and returns the temporary path to
  // write it to. Throws InputError if it is an input or its directory does not exist.
  std::string Add(const std::string& flag, const std::string& path);
  // A stream on Add(flag, path); Commit closes and checks it.
  std::ostream& Open(const std::string& flag, const std::string& path);
  // A fresh directory inside `dir` for a writer that takes a directory; each of `names` it writes
  // there is registered as the output dir/name.
  std::filesystem::path AddDirectory(const std::string& flag, const std::filesystem::path& dir,
                                     const std::vector<std::string>& names);
  // Closes and checks every stream, checks every temporary exists, then renames all over their
  // targets. Throws std::runtime_error (exit 1) naming the file if a write failed (e.g. a full disk).
  void Commit();

 private:
  struct File {
    std::string flag, target, temporary;
    std::unique_ptr<std::ofstream> stream;  // if opened through Open
  };
  void Refuse(const std::string& flag, const std::string& path) const;
  void Discard() noexcept;

  std::vector<std::string> inputs_;
  std::vector<File> files_;
  std::vector<std::filesystem::path> directories_;  // staging directories to remove
  bool committed_ = false;
};

// SIGINT and SIGTERM: remove every pending temporary, say so on stderr and exit 130.
void InstallInterruptHandler();

// Flushes stdout; throws std::runtime_error (exit 1) if anything written to it was lost (a closed
// stdout, a full disk), so that a lost JSON result is never a success.
void CheckStdout();

}  // namespace pushgrasp
