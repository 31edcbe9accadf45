#include "app/render/VideoFile.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "app/render/ImageFiles.h"
#include "geo/AtomicFile.h"
#include "geo/Error.h"

extern char** environ;

namespace tc::render {

namespace fs = std::filesystem;

namespace {

struct Container {
  const char* ext;
  const char* format;  ///< ffmpeg's muxer (the temporary's name does not tell it)
};
constexpr Container kContainers[] = {
    {".mp4", "mp4"}, {".mov", "mov"}, {".mkv", "matroska"}, {".webm", "webm"}, {".gif", "gif"}};

const Container* containerOf(const std::string& path) {
  const std::string e = lowerExtension(path);
  for (const Container& c : kContainers)
    if (e == c.ext) return &c;
  return nullptr;
}

bool executable(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

/// SIGPIPE ignored while a video is written: a write to an ffmpeg that has stopped fails with
/// EPIPE (reported with ffmpeg's message) instead of killing terracast.
struct IgnoreSigpipe {
  struct sigaction old {};
  IgnoreSigpipe() {
    struct sigaction sa {};
    sa.sa_handler = SIG_IGN;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGPIPE, &sa, &old);
  }
  ~IgnoreSigpipe() { ::sigaction(SIGPIPE, &old, nullptr); }
};

}  // namespace

bool isVideoName(const std::string& path) { return containerOf(path) != nullptr; }

bool isOtherVideoName(const std::string& path) {
  static const char* const kOthers[] = {".avi", ".m4v", ".mpg", ".mpeg", ".mp2", ".m2v", ".ts",  ".mts", ".m2ts",
                                        ".ogv", ".ogg", ".wmv", ".asf",  ".flv", ".f4v", ".3gp", ".vob", ".apng"};
  const std::string e = lowerExtension(path);
  for (const char* o : kOthers)
    if (e == o) return true;
  return false;
}

std::string findFfmpeg() {
  if (const char* e = std::getenv("TC_FFMPEG"); e && *e) return executable(e) ? e : "";
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string d; std::getline(dirs, d, ':');)
    if (!d.empty() && executable(d + "/ffmpeg")) return d + "/ffmpeg";
  return "";
}

VideoFile::VideoFile(std::string path, int width, int height, double fps)
    : path_(std::move(path)), width_(width), height_(height) {
  const Container* c = containerOf(path_);
  if (!c) throw fileError(path_, std::string("is no video name (") + kVideoNames + ")");
  if (!(width > 0 && height > 0 && fps > 0 && fps <= 1000))
    throw fileError(path_, "a video needs a size and a frame rate of up to 1000 frames a second");
  const std::string ffmpeg = findFfmpeg();
  if (ffmpeg.empty())
    throw fileError(path_, std::string("writing a video needs ffmpeg, which is not installed") +
                               (std::getenv("TC_FFMPEG") ? " at $TC_FFMPEG" : " (on PATH)") +
                               "; install it (apt-get install ffmpeg) or write the frames as images "
                               "(-o DIR or -o frames/f_%05d.png)");
  geo::checkCanWrite(path_, "-o");
  const fs::path p(path_);
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  tmp_ = (dir / ("." + p.filename().string() + ".tmp-" + std::to_string(::getpid()))).string();
  char log[] = "/tmp/terracast-ffmpeg-XXXXXX";
  const int lfd = ::mkstemp(log);
  if (lfd < 0) throw fileError(path_, std::string("cannot make a file for ffmpeg's messages: ") + std::strerror(errno));
  ::close(lfd);
  log_ = log;

  char size[32], rate[32];
  std::snprintf(size, sizeof size, "%dx%d", width, height);
  std::snprintf(rate, sizeof rate, "%.9g", fps);
  const std::string fmt = c->format;
  // sRGB pixels to BT.709 YUV (tagged so: players convert back), even sizes for 4:2:0.
  // (The matrix is scale's only where scale itself makes the YUV: format= right after it.)
  const std::string yuv = "pad=ceil(iw/2)*2:ceil(ih/2)*2,scale=out_color_matrix=bt709:out_range=tv,format=yuv420p";
  std::vector<std::string> args = {ffmpeg,     "-hide_banner", "-nostats", "-loglevel",   "error", "-f",
                                   "rawvideo", "-pix_fmt",     "rgba",     "-video_size", size,    "-framerate",
                                   rate,       "-i",           "pipe:0",   "-an"};
  const auto add = [&](std::initializer_list<const char*> more) {
    for (const char* m : more) args.emplace_back(m);
  };
  if (fmt == "gif") {
    add({"-vf", "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=sierra2_4a"});
  } else {
    args.insert(args.end(), {"-vf", yuv});
    add({"-colorspace", "bt709", "-color_primaries", "bt709", "-color_trc", "iec61966-2-1"});
    if (fmt == "webm")
      add({"-c:v", "libvpx-vp9", "-crf", "30", "-b:v", "0", "-row-mt", "1"});
    else
      add({"-c:v", "libx264", "-preset", "medium", "-crf", "18"});
    if (fmt == "mp4" || fmt == "mov") add({"-movflags", "+faststart"});
  }
  args.insert(args.end(), {"-f", fmt, "-y", tmp_});

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw fileError(path_, std::string("cannot make a pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[0], 0);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, log_.c_str(), O_WRONLY | O_TRUNC, 0);
  std::vector<char*> argv;
  for (std::string& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  const int rc = ::posix_spawn(&pid_, ffmpeg.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    pid_ = -1;
    ::unlink(log_.c_str());
    throw fileError(path_, "cannot start " + ffmpeg + ": " + std::strerror(rc));
  }
  pipe_ = fds[1];
}

VideoFile::~VideoFile() {
  if (!done_) abort();
}

std::string VideoFile::ffmpegMessage() const {
  std::ifstream in(log_);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::string clean;  // one line, printable (issue 11: no raw bytes echoed)
  for (const char ch : last) clean += (ch >= 32 && ch < 127) ? ch : '?';
  if (clean.size() > 200) clean = clean.substr(0, 200) + "...";
  return clean.empty() ? "no message" : clean;
}

int VideoFile::reap() {
  int st = 0;
  while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  return st;
}

void VideoFile::abort() {
  if (pipe_ >= 0) ::close(pipe_);
  pipe_ = -1;
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    reap();
  }
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
  if (!log_.empty()) ::unlink(log_.c_str());
  done_ = true;
}

void VideoFile::fail(const std::string& why) {
  const std::string msg = why + " (ffmpeg: " + ffmpegMessage() + ")";
  abort();
  throw fileError(path_, msg);
}

void VideoFile::add(const Frame& f) {
  if (done_) throw fileError(path_, "the video is already finished");
  if (f.width != width_ || f.height != height_) fail("a frame of another size than the video's");
  const IgnoreSigpipe guard;
  const char* p = reinterpret_cast<const char*>(f.rgba.data());
  size_t left = f.rgba.size();
  while (left > 0) {
    const ssize_t n = ::write(pipe_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      // ffmpeg has gone: say how it ended.
      ::close(pipe_);
      pipe_ = -1;
      const int st = reap();
      fail("ffmpeg stopped after " + std::to_string(frames_) + " frames" +
           (WIFEXITED(st) ? " (exit " + std::to_string(WEXITSTATUS(st)) + ")" : " (killed)"));
    }
    p += n;
    left -= size_t(n);
  }
  ++frames_;
}

void VideoFile::finish() {
  if (done_) throw fileError(path_, "the video is already finished");
  ::close(pipe_);
  pipe_ = -1;
  const int st = reap();
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
    fail(WIFEXITED(st) ? "ffmpeg failed (exit " + std::to_string(WEXITSTATUS(st)) + ")" : "ffmpeg was killed");
  // ffmpeg closed the file; make it durable before it appears under its name.
  const int fd = ::open(tmp_.c_str(), O_RDONLY | O_CLOEXEC);
  struct stat st2 {};
  if (fd < 0 || ::fstat(fd, &st2) != 0 || st2.st_size == 0 || ::fsync(fd) != 0) {
    if (fd >= 0) ::close(fd);
    fail("ffmpeg wrote no video");
  }
  ::close(fd);
  if (::rename(tmp_.c_str(), path_.c_str()) != 0)
    fail(std::string("cannot rename the video into place: ") + std::strerror(errno));
  const fs::path parent = fs::path(path_).parent_path();
  geo::syncDirectory(parent.empty() ? "." : parent.string());
  tmp_.clear();
  ::unlink(log_.c_str());
  done_ = true;
}

}  // namespace tc::render
