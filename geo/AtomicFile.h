#pragma once
// Output files that never appear half-written (issue 11): every file terracast writes (images,
// sidecars, bench CSV/JSON, flight recordings, store files) goes through AtomicFile. The bytes
// go to a temporary name in the same directory; commit() checks every write, fsyncs, closes
// (checked) and renames onto the final name, then fsyncs the directory. On any failure, or when
// an AtomicFile is destroyed without commit(), the temporary is removed and nothing is at the
// final name that was not there before. Errors are tc::Error naming the final path.

#include <cstddef>
#include <string>
#include <string_view>

namespace tc::geo {

class AtomicFile {
 public:
  /// Creates the temporary `DIR/.NAME.tmp-PID-K` (throws tc::Error "PATH: cannot create ...").
  explicit AtomicFile(std::string path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();  ///< without a successful commit(): closes and removes the temporary

  const std::string& path() const { return path_; }
  /// Appends bytes; throws tc::Error "PATH: write failed: REASON" (e.g. no space left on device).
  void write(const void* data, size_t bytes);
  void write(std::string_view text) { write(text.data(), text.size()); }
  /// fsync, close, rename onto path(), fsync the directory. Throws tc::Error naming path() and
  /// removes the temporary if any step fails.
  void commit();

 private:
  void fail(const std::string& what);
  std::string path_, tmp_;
  int fd_ = -1;
};

/// `bytes` to `path` through an AtomicFile.
void writeFileAtomically(const std::string& path, std::string_view bytes);

/// Checks before any work is done that an output file can be created at `path`: its directory
/// exists, is a directory and is writable, and `path` is not a directory. Throws tc::Error
/// "OPTION: PATH: problem" otherwise.
void checkCanWrite(const std::string& path, const std::string& option);

/// fsyncs a directory (after a rename into it), so the new entry survives a power cut.
/// Returns false if it could not be opened or synced.
bool syncDirectory(const std::string& dir);

}  // namespace tc::geo
