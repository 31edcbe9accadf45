#include "geo/AtomicFile.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "geo/Error.h"

namespace tc::geo {

namespace fs = std::filesystem;

namespace {

std::string parentOf(const std::string& path) {
  const std::string p = fs::path(path).parent_path().string();
  return p.empty() ? "." : p;
}

std::string errnoText(int e) { return std::strerror(e); }

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  // Same directory, so the rename is atomic and on the same file system; a leading dot and the
  // writer's pid so that it is neither mistaken for the output nor shared between processes;
  // the final extension kept last for tools that go by it.
  static std::atomic<unsigned> counter{0};
  const fs::path p(path_);
  std::string name = "." + p.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                     std::to_string(counter.fetch_add(1)) + p.extension().string();
  tmp_ = (fs::path(parentOf(path_)) / name).string();
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd_ < 0) throw fileError(path_, "cannot create: " + errnoText(errno));
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFile::fail(const std::string& what) {
  const int e = errno;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(tmp_.c_str());
  throw fileError(path_, what + ": " + errnoText(e));
}

void AtomicFile::write(const void* data, size_t bytes) {
  if (fd_ < 0) throw fileError(path_, "write after a failure or commit");
  const auto* p = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t w = ::write(fd_, p, bytes);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      if (w == 0) errno = EIO;
      fail("write failed");
    }
    p += w;
    bytes -= size_t(w);
  }
}

void AtomicFile::commit() {
  if (fd_ < 0) throw fileError(path_, "commit after a failure or commit");
  // fsync reports the delayed write errors (a full disk on ext4/XFS with delayed allocation,
  // NFS) that write() did not; close can report them too.
  if (::fsync(fd_) != 0) fail("cannot write (fsync)");
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmp_.c_str());
    errno = e;
    throw fileError(path_, "cannot write (close): " + errnoText(e));
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp_.c_str());
    throw fileError(path_, "cannot move into place: " + errnoText(e));
  }
  syncDirectory(parentOf(path_));  // best effort: the file is complete either way
}

void writeFileAtomically(const std::string& path, std::string_view bytes) {
  AtomicFile f(path);
  f.write(bytes);
  f.commit();
}

void checkCanWrite(const std::string& path, const std::string& option) {
  const std::string what = option + ": " + path;
  if (path.empty()) throw Error(option + ": empty file name");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw fileError(what, "is a directory; give a file name");
  const std::string dir = parentOf(path);
  if (::stat(dir.c_str(), &st) != 0)
    throw fileError(what, "cannot write: the directory " + dir + " does not exist (create it first)");
  if (!S_ISDIR(st.st_mode)) throw fileError(what, "cannot write: " + dir + " is not a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw fileError(what, "cannot write: the directory " + dir + " is not writable (" + errnoText(errno) + ")");
}

bool syncDirectory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

}  // namespace tc::geo
