#pragma once
// A flight written as one video file (issue 16): `render --flight F -o flight.mp4`. The frames'
// sRGB pixels are piped, raw, into ffmpeg (Debian's `ffmpeg`, found on PATH), which encodes them
// into a temporary name beside the video; only when ffmpeg has finished without an error is it
// renamed onto the video's name. A failed or interrupted encode leaves nothing (issue 11).

#include <string>
#include <sys/types.h>

#include "app/render/RayCaster.h"

namespace tc::render {

/// Whether `path` names a video: .mp4, .mov, .mkv, .webm or .gif (case-insensitive).
bool isVideoName(const std::string& path);
/// Whether `path` ends like a video of a kind terracast does not write (.avi, .m4v, .mpg, .ogv,
/// .wmv, .flv, ...): refused rather than taken for a frames directory.
bool isOtherVideoName(const std::string& path);
/// For errors: what a video's name may end in.
inline constexpr const char* kVideoNames = ".mp4, .mov, .mkv, .webm or .gif";
/// The ffmpeg that videos are encoded with: $TC_FFMPEG if set, else `ffmpeg` on PATH; empty
/// when there is none.
std::string findFfmpeg();

class VideoFile {
 public:
  /// Starts ffmpeg encoding `width` x `height` frames at `fps` into a temporary name beside
  /// `path`: H.264 (yuv420p, CRF 18) in .mp4/.mov/.mkv, VP9 in .webm, a palette GIF in .gif;
  /// odd sizes padded to even ones for yuv420p. Throws tc::Error naming `path` when the name is
  /// no video, ffmpeg is not installed (what to install) or cannot start.
  VideoFile(std::string path, int width, int height, double fps);
  VideoFile(const VideoFile&) = delete;
  VideoFile& operator=(const VideoFile&) = delete;
  /// Without a successful finish(): ffmpeg is stopped and the temporary removed.
  ~VideoFile();

  /// The frame's sRGB pixels, in order. Throws tc::Error naming the video when ffmpeg has
  /// stopped (its last message).
  void add(const Frame& frame);
  /// Ends the stream, waits for ffmpeg and renames the video onto its name. Throws tc::Error
  /// naming the video with ffmpeg's last message when it failed (and removes the temporary).
  void finish();
  int frames() const { return frames_; }

 private:
  /// Waits for ffmpeg to end (through EINTR) and forgets it: its wait status.
  int reap();
  void abort();
  [[noreturn]] void fail(const std::string& why);
  std::string ffmpegMessage() const;
  std::string path_, tmp_, log_;
  int width_ = 0, height_ = 0, frames_ = 0;
  int pipe_ = -1;
  pid_t pid_ = -1;
  bool done_ = false;
};

}  // namespace tc::render
