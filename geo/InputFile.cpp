#include "geo/InputFile.h"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "geo/Error.h"

namespace tc {

Error openError(const std::string& path, const std::string& what, int err) {
  switch (err) {
    case ENOENT:
      return fileError(path, "no such " + what);
    case ENOTDIR:
      return fileError(path, "no such " + what + " (a part of the path is not a directory)");
    case ELOOP:
      return fileError(path, "is a symbolic link loop (or a chain of too many links), not a " + what);
    case EACCES:
      return fileError(path, "cannot read the " + what + ": permission denied");
    default:
      return fileError(path, "cannot open the " + what + ": " + std::strerror(err));
  }
}

namespace {

const char* kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

Error notRegular(const std::string& path, const std::string& what, mode_t mode) {
  return fileError(path, std::string("is ") + kindOf(mode) + ", not a " + what + " (only regular files are read)");
}

}  // namespace

InputFile::InputFile(const std::string& path, const std::string& what, uint64_t maxBytes) : path_(path), what_(what) {
  // stat before open: opening a device can do things (a tape rewinds), a FIFO would block.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw openError(path, what, errno);
  if (!S_ISREG(st.st_mode)) throw notRegular(path, what, st.st_mode);
  // O_NONBLOCK: should it have been swapped for a FIFO since the stat, open does not wait for a
  // writer; fstat below then refuses it.
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd_ < 0) throw openError(path, what, errno);
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    const mode_t mode = st.st_mode;
    ::close(fd_);
    fd_ = -1;
    throw notRegular(path, what, mode);
  }
  size_ = uint64_t(st.st_size);
  if (size_ > maxBytes) {
    ::close(fd_);
    fd_ = -1;
    throw fileError(path, "is " + std::to_string(size_) + " bytes, more than a " + what + " can be (at most " +
                              std::to_string(maxBytes) + ")");
  }
  // Regular files never block; clear the flag so that reads behave as usual.
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
}

InputFile::InputFile(InputFile&& o) noexcept { *this = std::move(o); }

InputFile& InputFile::operator=(InputFile&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(o.path_);
    what_ = std::move(o.what_);
    fd_ = o.fd_;
    size_ = o.size_;
    o.fd_ = -1;
  }
  return *this;
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

int InputFile::release() {
  const int fd = fd_;
  fd_ = -1;
  return fd;
}

std::string InputFile::read(uint64_t bytes) {
  // Never more than the size seen at open: a file that grows while it is read is not followed.
  std::string out(size_t(std::min(bytes, size_)), '\0');
  size_t done = 0;
  while (done < out.size()) {
    const ssize_t r = ::read(fd_, out.data() + done, out.size() - done);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw fileError(path_, "cannot read the " + what_ + ": " + std::strerror(errno));
    if (r == 0) break;  // shrank since it was opened
    done += size_t(r);
  }
  out.resize(done);
  return out;
}

std::string readInputFile(const std::string& path, const std::string& what, uint64_t maxBytes) {
  InputFile f(path, what, maxBytes);
  return f.read(f.size());
}

void checkInputPath(const std::string& path, const std::string& what) {
  if (path.rfind("/vsi", 0) == 0) return;  // GDAL's virtual file systems
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    // "NETCDF:file.nc:var", "HDF5:..." name a subdataset, not a file: GDAL parses them.
    if (err == ENOENT && path.find(':') != std::string::npos) return;
    throw err == ENOENT ? fileError(path, "no such file") : openError(path, what, err);
  }
  if (!S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) throw notRegular(path, what, st.st_mode);
}

}  // namespace tc
