#pragma once
// Reading a file that terracast did not write itself (a store's manifest and level files, a
// source raster, a CPT, a flight, a camera set, a sidecar, a viewer script), trusting nothing
// about it: regular files only, after following symbolic links (a loop is an error), opened
// without blocking on a FIFO, and never read past a size limit given before reading. Any thread.

#include <cstdint>
#include <limits>
#include <string>

#include "geo/Error.h"

namespace tc {

constexpr uint64_t kNoSizeLimit = std::numeric_limits<uint64_t>::max();

/// An open regular file; closed on destruction. Move-only.
class InputFile {
 public:
  /// Opens `path` for reading. Throws tc::Error "PATH: problem" when it does not exist, is a
  /// symbolic link loop, is not a regular file (a FIFO, a device, a socket, a directory), cannot
  /// be opened, or holds more than maxBytes. `what` names what the file should be ("flight
  /// file"), for the messages: "PATH: no such flight file".
  InputFile(const std::string& path, const std::string& what, uint64_t maxBytes = kNoSizeLimit);
  InputFile(InputFile&& o) noexcept;
  InputFile& operator=(InputFile&& o) noexcept;
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  ~InputFile();

  int fd() const { return fd_; }
  /// Bytes, as fstat saw them when the file was opened.
  uint64_t size() const { return size_; }
  const std::string& path() const { return path_; }
  /// The next (at most) `bytes` bytes from the current position; fewer at the end of the file.
  /// Throws tc::Error on a read error.
  std::string read(uint64_t bytes);
  /// Gives up ownership of the descriptor (the caller closes it).
  int release();

 private:
  std::string path_, what_;
  int fd_ = -1;
  uint64_t size_ = 0;
};

/// The whole of a regular file of at most maxBytes bytes (InputFile's checks and messages).
std::string readInputFile(const std::string& path, const std::string& what, uint64_t maxBytes);

/// The message for a failed stat or open of `path` (errno `err`): "PATH: no such WHAT", "PATH: is
/// a symbolic link loop ...", "PATH: cannot read the WHAT: permission denied".
Error openError(const std::string& path, const std::string& what, int err);

/// For a path that a library opens itself (GDAL): throws as InputFile would unless it is a
/// regular file or a directory. GDAL's virtual paths (/vsi...) and subdataset names (DRIVER:...)
/// are left to the library.
void checkInputPath(const std::string& path, const std::string& what);

}  // namespace tc
