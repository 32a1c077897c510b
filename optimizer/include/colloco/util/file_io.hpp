// Reading input files and writing output files with errors that name the path and the system's
// reason, and an atomic write that never leaves a truncated file in place.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace colloco {

/// An output file that could not be written (full disk, read-only folder, path too long): the
/// message is "PATH: cannot write the file: REASON". The `colloco` CLI exits with its I/O code.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads the whole file at `path` into `content`. Returns an empty string on success, else the
/// reason it could not ("is a directory", "No such file or directory", "Permission denied", ...).
std::string readWholeFile(const std::string& path, std::string& content);

/// Byte offset of the first byte of `text` that is not valid UTF-8 (overlong forms, surrogates
/// and code points above U+10FFFF count as invalid), or std::string::npos.
std::size_t firstInvalidUtf8(const std::string& text);

/// 1-based line of byte `offset` in `text`.
int lineAt(const std::string& text, std::size_t offset);

/// Writes `content` to `path` atomically: a temporary file in the same folder, every write,
/// fsync and close checked, then a rename. On failure the temporary file is removed, the file
/// previously at `path` (if any) is untouched, and OutputError names `path` and the reason.
void writeFileAtomically(const std::string& path, const std::string& content);

/// Creates `dir` and its parents if missing; OutputError "DIR: cannot create the directory:
/// REASON" if it cannot.
void createDirectories(const std::string& dir);

/// Moves the finished temporary file `tmp` to `path` (rename), or removes `tmp` and throws
/// OutputError naming `path` and the reason.
void moveIntoPlace(const std::string& tmp, const std::string& path);

/// Temporary files of this process that a SIGINT or SIGTERM handler removes before the process
/// ends (installRemovalOnSignal). Register a name before creating the file, unregister it after
/// it was renamed or removed. At most 64 names at a time; more are not registered (they then
/// stay behind on a signal, as without the handler).
void registerTemporaryFile(const std::string& path);
void unregisterTemporaryFile(const std::string& path);

/// Installs handlers for SIGINT and SIGTERM that unlink the registered temporary files and then
/// end the process with the signal's default action.
void installRemovalOnSignal();

}  // namespace colloco
