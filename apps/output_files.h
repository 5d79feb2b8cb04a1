// A run's output files, written whole or not at all: each goes to a temporary file in its target's
// directory (the same name ending, so that writers still see .png or .svg) and all are renamed over
// their targets together at Commit, after every stream was closed and checked. An interrupted or
// failed run leaves the old set untouched (the temporaries are removed, also on SIGINT), and two
// runs into one directory never interleave bytes in one file.
//
// Only what is ours is replaced: a symbolic link is written through (the file it points to is
// replaced, the link stays); a character device or FIFO (/dev/null, /dev/stdout, a named pipe) is
// written into at Commit, never replaced; a read-only file, a directory, a block device or a socket
// is refused, and so is any output that is the same file as an input.
#pragma once

#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace pushgrasp {

// A result that could not be written (a full disk, a closed stdout): exit 1, said as it is rather
// than as an internal error.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OutputSet {
 public:
  // `inputs`: the files the run read (empty strings are ignored); an output that is one of them
  // (the same file, also through a link) is refused.
  explicit OutputSet(std::vector<std::string> inputs);
  ~OutputSet();  // removes the temporaries unless committed
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // Registers `path` (named by `flag` in messages) as an output and returns the temporary path to
  // write it to, already created, so that a place that cannot be written fails now, before the work.
  // Throws InputError if it is an input, a read-only file or not a file, or its directory does not
  // exist or cannot be written.
  std::string Add(const std::string& flag, const std::string& path);
  // A stream on Add(flag, path); Commit closes and checks it.
  std::ostream& Open(const std::string& flag, const std::string& path);
  // A fresh directory inside `dir` for a writer that takes a directory; each of `names` it writes
  // there is registered as the output dir/name.
  std::filesystem::path AddDirectory(const std::string& flag, const std::filesystem::path& dir,
                                     const std::vector<std::string>& names);
  // Closes and checks every stream, checks every temporary exists, writes the character devices and
  // FIFOs, then renames the rest over their targets. Throws WriteError (exit 1) naming the file if a
  // write failed (e.g. a full disk).
  void Commit();

 private:
  struct File {
    std::string flag, target;  // as the user gave it, for messages
    std::string destination;   // the target with its symbolic links followed
    bool copy_into = false;    // a character device or FIFO: written into, not replaced
    std::string temporary;
    std::unique_ptr<std::ofstream> stream;  // if opened through Open
  };
  File Check(const std::string& flag, const std::string& path) const;
  void Discard() noexcept;

  std::vector<std::string> inputs_;
  std::vector<File> files_;
  std::vector<std::filesystem::path> directories_;  // staging directories to remove
  bool committed_ = false;
};

// For a command whose output is a directory (--out DIR): creates it if missing and checks that a
// file can be created in it, before the work. Throws InputError naming `flag` and `dir`.
void PrepareOutputDirectory(const std::string& flag, const std::string& dir);

// `message` with every temporary or staging path of this process replaced by the user's path it
// stands for: errors from any writer name the file the user asked for, not the hidden temporary.
std::string WithUserPaths(std::string message);

// SIGINT and SIGTERM: remove every pending temporary, say so on stderr and exit 128 + the signal
// (130 and 143).
void InstallInterruptHandler();

// Flushes stdout; throws WriteError (exit 1) if anything written to it was lost (a closed stdout,
// a full disk), so that a lost JSON result is never a success.
void CheckStdout();

}  // namespace pushgrasp
