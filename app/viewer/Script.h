#pragma once
// The viewer's command language (issue 10): one line, one command, run against the model —
// `terracast view --script FILE` runs a file of them; they are the keys' and the mouse's actions
// in a form tests can replay. Needs no window: the commands only the window can carry out (draw
// frames, a window shot, the HUD, quit) come back as requests. Runs on the GL thread (commands
// that render or probe go through the model's caster).
//
//   goto POSITION [@ RANGE]    put a place on the centre, RANGE metres away (default 2000)
//   flyto POSITION [@ RANGE]   the same, animated along the geodesic
//   camera LAT,LON,ALT,HEADING,PITCH[,ROLL]
//   fly FORWARD RIGHT UP SECONDS   the keys' motion (each of the three in -10..10, 0..600 s)
//   zoom FACTOR [PX PY]        the wheel at a pixel (default the centre), FACTOR in (0, 100]
//   orbit DYAW DPITCH          left drag about the point under the centre (degrees, each +-360)
//   set OPTION VALUE           any option of the options model with the script scope
//   get OPTION                 prints OPTION=VALUE
//   mode M | refine R | lod L  short for set mode / set refine / set lod
//   frames N                   draw N frames (1..1000000) before the next line
//   wait [MAXFRAMES]           draw frames until the view has settled: a flyto or a flight played
//                              has ended and every tile the view wants is resident (nothing
//                              pending, loaded or uploaded); at most MAXFRAMES (default 10000),
//                              else the line fails ("wait: not settled after N frames")
//   measure [PLACE | pick [PX PY] | undo | clear]
//                              the measuring tool's path: a place added (as goto takes it, or the
//                              ground under a pixel, default the centre), the last one taken off,
//                              or all; prints the path's length along the geodesics and the ground
//   screenshot FILE.png        the view and its JSON sidecar
//   windowshot FILE.png        the window as shown, HUD included
//   hud on|off, help on|off, record [FILE], play FILE, quit

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace tc::viewer {

class ViewerModel;

/// `wait`'s cap on the frames it draws when none is given.
inline constexpr int kWaitFramesDefault = 10000;

/// What a command asks of the window loop.
struct ScriptRequests {
  int frames = 0;  ///< frames to draw before the next command
  int waitFrames = 0;  ///< wait: draw until settled, at most this many frames (0: no wait)
  bool quit = false;
  std::optional<bool> hud, help;  ///< show or hide them
  std::string windowshot;         ///< after the next frame is drawn, before it is shown
};

/// Runs one command line (comments '#' and blank lines do nothing). Bad input throws a one-line
/// tc::Error and leaves the model as it was; `get` and confirmations print on `out`.
void runCommand(ViewerModel& model, const std::string& line, ScriptRequests& requests, std::ostream& out);

/// The command names, for "did you mean" hints and the help.
const std::vector<std::string>& commandNames();

/// A script file being run: a line at a time, until one asks for frames.
class Script {
 public:
  Script() = default;
  Script(std::string name, std::vector<std::string> lines) : name_(std::move(name)), lines_(std::move(lines)) {}
  /// tc::Error "FILE: no such script" (or why it is not a regular file to read).
  static Script load(const std::string& path);

  /// Runs lines until one asks for frames or to quit, or the script ends. A bad line is reported
  /// on `err` as "terracast view: FILE: line N: MESSAGE" and the script goes on.
  void run(ViewerModel& model, ScriptRequests& requests, std::ostream& out, std::ostream& err);
  bool empty() const { return lines_.empty(); }
  bool finished() const { return next_ >= lines_.size(); }
  /// The line run last failed after it ran (a wait that never settled): reported as run() reports
  /// a bad line, and failed() from now on.
  void lastLineFailed(const std::string& message, std::ostream& err);
  /// Some line was bad (the viewer's exit status is then 1).
  bool failed() const { return failed_; }

 private:
  std::string name_;
  std::vector<std::string> lines_;
  size_t next_ = 0;
  bool failed_ = false;
};

}  // namespace tc::viewer
