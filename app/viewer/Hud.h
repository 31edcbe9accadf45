#pragma once
// The viewer's HUD (Dear ImGui, issue 6/10/16): fps, the earth model, residency and memory, the
// map furniture (legend, scale bar, north arrow, the read-out of the point under the cursor:
// app/draw/Furniture.h), every script-scoped render option in collapsible sections built
// from the options table (render::optionTable(): ranges, choices, types) and applied through the
// model's setOption (validated as the command line and scripts are), a goto field and the key
// help. Owns the ImGui context and its GLFW / OpenGL 3 backends; GL thread only.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "app/render/RayCaster.h"
#include "layers/Colormap.h"

struct GLFWwindow;

namespace tc::render {
struct OptionSpec;
}

namespace tc::viewer {

class ViewerModel;

class Hud {
 public:
  /// Starts Dear ImGui on the window's context after the window's own callbacks are set (its
  /// GLFW backend chains to them); tc::Error if the backends cannot start.
  explicit Hud(GLFWwindow* window);
  ~Hud();
  Hud(const Hud&) = delete;
  Hud& operator=(const Hud&) = delete;

  bool visible = true;  ///< F1
  bool help = false;    ///< the keys overlay
  bool measuring = false;  ///< M: the measuring tool (a click adds the place under it to the path)
  std::string message;  ///< the last bad entry (a value, a place), shown until the next good one
  std::string cursor = "-";

  /// The input the HUD takes now (typing in a field, dragging a slider): not the viewer's.
  bool wantsMouse() const;
  bool wantsKeyboard() const;
  /// Records one frame's wall time (ms) for the graph.
  void frameTime(float ms);

  /// Builds and draws the HUD over the bound framebuffer; changes go to the model (errors into
  /// `message`). Returns true when the user toggled vsync.
  bool draw(ViewerModel& model, const render::FrameTiming& last, bool& vsync);

 private:
  void stats(ViewerModel& model, const render::FrameTiming& last);
  void options(ViewerModel& model);
  std::optional<std::string> widget(const render::OptionSpec& s, const std::string& value);
  std::optional<std::string> textField(const render::OptionSpec& s, const std::string& value);
  std::optional<std::string> layerStack(ViewerModel& model, const render::OptionSpec& s);
  void helpOverlay(const ViewerModel& model);
  /// The map furniture (o.furniture) over the image, under the HUD's windows.
  void furniture(ViewerModel& model);
  /// The measured path (its legs on the ground) and a window with its lengths.
  void measureTool(ViewerModel& model);

  std::vector<float> frameMs_ = std::vector<float>(120, 0.f);
  size_t frameIdx_ = 0;
  std::map<std::string, std::array<char, 256>> text_;  ///< text fields by option name (and "goto")
  std::map<std::string, bool> editing_;                ///< a text field being typed in
  layers::Colormap colormap_;                           ///< the legend's, for colormapKey_
  std::string colormapKey_;
};

}  // namespace tc::viewer
