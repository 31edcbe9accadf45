#include "app/viewer/Hud.h"

#include <epoxy/gl.h>  // before GLFW, which must not pull in GL/gl.h itself
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <cstring>

#include "app/render/FrameFurniture.h"
#include "app/render/FrameParams.h"
#include "app/render/RenderOptions.h"
#include "app/render/StoreStack.h"
#include "app/viewer/ViewerModel.h"
#include "geo/Error.h"

namespace tc::viewer {

namespace {

/// Slider spans narrower than the table's valid range where the whole range would make a slider
/// useless (height scale 0.001..10000); always clamped into the table's [min, max], and typed
/// values (Ctrl+click) may go anywhere the table allows.
struct Span {
  const char* name;
  double lo, hi;
};
constexpr Span kSpans[] = {{"fov", 5, 120},          {"lod-bias", -4, 4}, {"height-scale", 0.1, 100},
                           {"refine-steps", 0, 64}, {"max-error", 0, 8}};
constexpr float kItemWidth = 150;
constexpr int kSliderIntMaxSpan = 1000;  // wider integer ranges get a typed field

std::pair<double, double> sliderSpan(const render::OptionSpec& s) {
  double lo = s.min, hi = s.max;
  for (const Span& sp : kSpans)
    if (std::strcmp(sp.name, s.name) == 0) {
      lo = std::clamp(sp.lo, s.min, s.max);
      hi = std::clamp(sp.hi, s.min, s.max);
    }
  return {lo, hi};
}

std::string text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

/// A Real option's slider; logarithmic over spans of two decades or more.
std::optional<std::string> realSlider(const char* label, double value, std::pair<double, double> span) {
  float v = float(value);
  const bool log = span.first > 0 && span.second / span.first >= 100;
  if (!ImGui::SliderFloat(label, &v, float(span.first), float(span.second), "%.3g",
                          log ? ImGuiSliderFlags_Logarithmic : ImGuiSliderFlags_None))
    return std::nullopt;
  return text(double(v));
}

}  // namespace

Hud::Hud(GLFWwindow* window) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the working directory
  ImGui::StyleColorsDark();
  ImGuiStyle& st = ImGui::GetStyle();  // compact: the panel stays small over the image
  st.FramePadding = ImVec2(4, 2);
  st.ItemSpacing = ImVec2(6, 3);
  st.WindowPadding = ImVec2(6, 6);
  if (!ImGui_ImplGlfw_InitForOpenGL(window, true) || !ImGui_ImplOpenGL3_Init("#version 450")) {
    ImGui::DestroyContext();
    throw Error("view: the HUD (Dear ImGui) cannot start on this OpenGL context");
  }
}

Hud::~Hud() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

bool Hud::wantsMouse() const { return visible && ImGui::GetIO().WantCaptureMouse; }
bool Hud::wantsKeyboard() const { return visible && ImGui::GetIO().WantCaptureKeyboard; }

void Hud::frameTime(float ms) {
  frameMs_[frameIdx_] = ms;
  frameIdx_ = (frameIdx_ + 1) % frameMs_.size();
}

void Hud::stats(ViewerModel& model, const render::FrameTiming& last) {
  // Compact (issue 16: the HUD covers at most a tenth of the window): a line each for the frame
  // time, the earth model and accuracy, residency and memory; the graph in the options section.
  const float ms = frameMs_[(frameIdx_ + frameMs_.size() - 1) % frameMs_.size()];
  ImGui::Text("%.0f fps  %.2f ms  (GPU %.2f ms)", ms > 0 ? 1000.0 / double(ms) : 0.0, double(ms), last.gpuMs);
  // The earth model this frame used (--earth auto resolves per store: docs/GLOBE.md).
  // Several stores: each one's (a projected store may be curved or left out while the globe is cast).
  const char* autoNote = model.options().earth == render::EarthModel::Auto ? " (auto)" : "";
  std::string earth;
  if (const render::StoreStack* st = model.stack())
    earth = st->earthText(model.pose());
  else if (const render::RayCaster* rc = model.caster())
    earth = render::toString(rc->frameModel(model.camera()));
  const render::RenderOptions& o = model.options();
  const bool autoAccuracy = o.lod == render::LodMode::Auto && o.refine == render::RefineMode::Auto;
  char maxError[48];
  std::snprintf(maxError, sizeof maxError, "max-error %g px", o.maxErrorPx);
  ImGui::Text("earth %s%s, %s", earth.c_str(), autoNote,
              autoAccuracy ? maxError : render::accuracyText(o).c_str());
  if (const clipmap::ClipmapCache* c = model.caster() ? model.caster()->cache() : nullptr) {
    ImGui::Text("tiles %zu GPU, %zu RAM, %zu loading", c->tilesResident(), c->tilesInRam(), last.residency.pending);
    ImGui::Text("%.0f MiB RAM, %.0f MiB VRAM", double(c->tilesInRam() * model.store().manifest().tileBytes()) / 1048576.0,
                double(c->vramBytesNeeded()) / 1048576.0);
  }
  if (!(model.options().furniture & draw::kReadout)) ImGui::Text("cursor %s", cursor.c_str());
  if (model.recording()) ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "recording %s", model.recordPath().c_str());
}

std::optional<std::string> Hud::textField(const render::OptionSpec& s, const std::string& value) {
  std::array<char, 256>& buf = text_[s.name];
  if (!editing_[s.name]) std::snprintf(buf.data(), buf.size(), "%s", value.c_str());  // follow the model
  const bool enter = ImGui::InputText(s.name, buf.data(), buf.size(), ImGuiInputTextFlags_EnterReturnsTrue);
  editing_[s.name] = ImGui::IsItemActive();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s (%s; Enter applies)", s.help, s.validRange().c_str());
  if (enter) return std::string(buf.data());
  return std::nullopt;
}

/// One option's widget, from its table row; the new value's text when the user changed it.
std::optional<std::string> Hud::widget(const render::OptionSpec& s, const std::string& value) {
  using T = render::OptionType;
  std::optional<std::string> changed;
  switch (s.type) {
    case T::Real:
      changed = realSlider(s.name, std::strtod(value.c_str(), nullptr), sliderSpan(s));
      break;
    case T::Int: {
      int v = std::atoi(value.c_str());
      const auto [lo, hi] = sliderSpan(s);
      if (hi - lo <= kSliderIntMaxSpan ? ImGui::SliderInt(s.name, &v, int(lo), int(hi))
                                       : ImGui::InputInt(s.name, &v, 1, 100, ImGuiInputTextFlags_EnterReturnsTrue))
        changed = std::to_string(v);
      break;
    }
    case T::Choice: {
      int k = 0;
      for (size_t i = 0; i < s.choices.size(); ++i)
        if (value == s.choices[i]) k = int(i);
      if (ImGui::Combo(s.name, &k, s.choices.data(), int(s.choices.size()))) changed = s.choices[size_t(k)];
      break;
    }
    case T::OnOff:
    case T::Flag: {
      bool on = value == "on";
      if (ImGui::Checkbox(s.name, &on)) changed = on ? "on" : "off";
      break;
    }
    case T::Sun: {  // two sliders: azimuth within the table's range, elevation above the horizon
      const size_t comma = value.find(',');
      const double az = std::strtod(value.c_str(), nullptr), el = std::strtod(value.c_str() + comma + 1, nullptr);
      const std::string name = s.name;
      if (auto a = realSlider((name + " azimuth").c_str(), az, {std::max(0.0, s.min), std::min(360.0, s.max)}))
        changed = *a + "," + text(el);
      if (auto e = realSlider((name + " elevation").c_str(), el, {0, 90})) changed = text(az) + "," + *e;
      break;
    }
    default:  // names, paths, ranges: typed, applied on Enter
      return textField(s, value);
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s (%s)", s.help, s.validRange().c_str());
  return changed;
}

/// The colour layers drawn now, bottom first: a checkbox (on/off) and an opacity slider each,
/// then the typed field of the option (another stack: names, order).
std::optional<std::string> Hud::layerStack(ViewerModel& model, const render::OptionSpec& s) {
  std::optional<std::string> changed;
  const render::RayCaster* rc = model.caster();
  if (rc && !rc->colorLayers().empty()) {
    std::vector<render::LayerChoice> layers = rc->colorLayers();
    for (size_t k = layers.size(); k-- > 0;) {  // the top layer first, as a layer panel lists them
      render::LayerChoice& c = layers[k];
      ImGui::PushID(int(k));
      bool on = c.visible;
      float opacity = float(c.opacity);
      const bool toggled = ImGui::Checkbox("##on", &on);
      ImGui::SameLine();
      const bool slid = ImGui::SliderFloat(c.name.c_str(), &opacity, 0.f, 1.f, "%.2f");
      if (ImGui::IsItemHovered()) {
        const clipmap::Store* st = rc->colorStore(k);
        ImGui::SetTooltip("%s: %lld x %lld texels, %.1f MiB on the GPU", c.name.c_str(),
                          st ? (long long)st->manifest().width : 0LL, st ? (long long)st->manifest().height : 0LL,
                          double(rc->colorGpuBytes(k)) / 1048576.0);
      }
      ImGui::PopID();
      if (toggled || slid) {
        c.visible = on;
        c.opacity = std::clamp(double(opacity), 0.0, 1.0);
        changed = render::formatLayers(layers);
      }
    }
  } else {
    ImGui::TextDisabled("no colour layer drawn (mode %s)", render::toString(model.options().mode));
  }
  if (auto typed = textField(s, model.option(s.name))) changed = typed;
  return changed;
}

void Hud::options(ViewerModel& model) {
  // One header, closed at first (a small panel), the option groups inside it, then the frame times.
  if (!ImGui::CollapsingHeader("options")) return;
  const char* group = nullptr;
  bool open = false;
  for (const render::OptionSpec& s : render::optionTable()) {
    if (!(s.scope & render::kScript)) continue;
    if (!group || std::strcmp(group, s.group) != 0) {
      if (group && open) ImGui::TreePop();
      group = s.group;
      open = ImGui::TreeNode(group);
    }
    if (!open) continue;
    const bool isLayers = std::strcmp(s.name, "layers") == 0;
    if (auto v = isLayers ? layerStack(model, s) : widget(s, model.option(s.name))) {
      try {
        model.setOption(s.name, *v);  // the options model's checks, as for the command line
        message.clear();
      } catch (const std::exception& e) {
        message = e.what();
      }
    }
  }
  if (group && open) ImGui::TreePop();
  if (ImGui::TreeNode("frame times"))  {
    ImGui::PlotLines("##ms", frameMs_.data(), int(frameMs_.size()), int(frameIdx_), "frame ms", 0.f, 40.f,
                     ImVec2(230, 30));
    ImGui::TreePop();
  }
}

void Hud::helpOverlay(const ViewerModel& model) {
  const render::RenderOptions& o = model.options();
  ImGui::SetNextWindowPos(ImVec2(float(o.width) / 2, float(o.height) / 2), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::Begin("keys", &help, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::TextUnformatted(
      "W/S/A/D fly (speed by height above ground), Shift x5, Q/E down/up\n"
      "right drag: look around    left drag: orbit the point under the cursor\n"
      "wheel: zoom towards the cursor    G: goto from the terminal (or the goto field)\n"
      "O / Home: back to the overview (the whole globe)    click a placemark: fly there\n"
      "1-7: view modes    R: refinement    V: vsync    P: screenshot + JSON\n"
      "M: measure (click the ground: a path; Backspace undo, Delete clear)\n"
      "F: record a flight    H: this help    F1: HUD on/off    Esc: quit");
  ImGui::End();
}

void Hud::furniture(ViewerModel& model) {
  const render::RenderOptions& o = model.options();
  if (o.furniture == 0 && o.placemarks.empty() && o.placemarksFile.empty()) return;
  draw::FurnitureScene sc;
  sc.width = o.width;
  sc.height = o.height;
  sc.ground = [&model](int px, int py) -> std::optional<draw::GroundPoint> {
    glm::dvec3 h;
    if (!model.probe(px, py, h)) return std::nullopt;
    const geo::LatLon ll = model.georef().gridToGeo({h.x, h.y});
    return draw::GroundPoint{ll.latDeg, ll.lonDeg, h.z};
  };
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  if (mouse.x >= 0 && mouse.y >= 0 && mouse.x < float(o.width) && mouse.y < float(o.height)) {
    sc.readoutAt = std::make_pair(int(mouse.x), int(mouse.y));
    sc.readoutLabel = "cursor";
  }
  const geo::CameraPose& pose = model.pose();
  try {
    sc.placemarks = render::placemarksOf(o);  // the file was read when it was set (cached)
  } catch (const std::exception& e) {
    message = e.what();
  }
  if (!sc.placemarks.empty()) sc.project = render::placemarkProjector(model.stores(), pose, o, o.width, o.height);
  sc.headingDeg = pose.headingDeg;
  sc.cameraAboveGroundM = pose.altM - model.groundAt({pose.latDeg, pose.lonDeg}) * o.heightScale;
  if (o.mode == render::ViewMode::Colormap || o.mode == render::ViewMode::Split) {
    // The frame's colour map (as the casters fit it), kept until the table or its range changes.
    const render::StoreStack* st = model.stack();
    const clipmap::Manifest& m = model.store().manifest();
    const std::optional<std::pair<double, double>> scene =
        st ? std::optional(st->sceneHeights()) : std::optional<std::pair<double, double>>();
    const std::pair<double, double> r = render::legendRange(m, o, scene);
    const std::string key = o.colormap + "|" + std::to_string(r.first) + "/" + std::to_string(r.second);
    if (key != colormapKey_) {
      colormap_ = render::frameColormap(m, o, scene);
      colormapKey_ = key;
    }
    sc.colormap = &colormap_;
    sc.legendLoM = r.first;
    sc.legendHiM = r.second;
  }
  const draw::FurnitureLayout l = draw::layoutFurniture(sc, o.furniture, o.coords);
  // A click on a placemark (its marker or label) flies there, as a goto does.
  if (!measuring && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !ImGui::GetIO().WantCaptureMouse)
    for (size_t k = 0; k < l.placemarks.size(); ++k) {
      const draw::FurnitureLayout::PlacemarkState& p = l.placemarks[k];
      if (p.seen && mouse.x >= p.x0 && mouse.x < p.x1 && mouse.y >= p.y0 && mouse.y < p.y1) {
        char where[64];
        std::snprintf(where, sizeof where, "%.9f, %.9f", sc.placemarks[k].latDeg, sc.placemarks[k].lonDeg);
        model.gotoText(where, ViewerModel::kGotoRangeM, true);
        break;
      }
    }
  // Below the HUD's windows (the background list), in the same pixels a render's furniture takes.
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const float fontPx = ImGui::GetFontSize() * float(l.textScale);
  for (const draw::FurnitureItem& it : l.items) {
    const ImU32 c = IM_COL32(it.colour[0], it.colour[1], it.colour[2], int(std::lround(it.alpha * 255)));
    switch (it.kind) {
      case draw::FurnitureItem::Rect:
        dl->AddRectFilled(ImVec2(it.x0, it.y0), ImVec2(it.x1, it.y1), c);
        break;
      case draw::FurnitureItem::Line:
        dl->AddLine(ImVec2(it.x0, it.y0), ImVec2(it.x1, it.y1), c, it.width);
        break;
      case draw::FurnitureItem::Triangle:
        dl->AddTriangleFilled(ImVec2(it.x0, it.y0), ImVec2(it.x1, it.y1), ImVec2(it.x2, it.y2), c);
        break;
      case draw::FurnitureItem::Text:
        dl->AddText(ImGui::GetFont(), fontPx, ImVec2(it.x0, it.y0), c, it.text.c_str());
        break;
    }
  }
}

void Hud::measureTool(ViewerModel& model) {
  const std::vector<geo::LatLon>& places = model.measurePlaces();
  if (!measuring && places.empty()) return;
  const render::RenderOptions& o = model.options();
  const measure::PathMeasure& m = model.measurement();
  // The path on the ground: each leg through its profile's samples, a dot at every place.
  const render::ImageProjector project = render::imageProjector(model.stores(), model.pose(), o, o.width, o.height);
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const ImU32 line = IM_COL32(255, 220, 40, 255), shade = IM_COL32(0, 0, 0, 160);
  if (project) {
    for (const measure::PathLeg& leg : m.legs) {
      std::vector<ImVec2> pts;
      for (const measure::ProfilePoint& p : leg.line) {
        const auto px = project(p.ll.latDeg, p.ll.lonDeg, p.heightM);
        if (px) pts.emplace_back(float(px->first), float(px->second));
      }
      if (pts.size() < 2) continue;
      dl->AddPolyline(pts.data(), int(pts.size()), shade, ImDrawFlags_None, 4.f);
      dl->AddPolyline(pts.data(), int(pts.size()), line, ImDrawFlags_None, 2.f);
    }
    for (const geo::LatLon& ll : places)
      if (const auto px = project(ll.latDeg, ll.lonDeg, std::nan(""))) {
        dl->AddCircleFilled(ImVec2(float(px->first), float(px->second)), 5.f, shade);
        dl->AddCircleFilled(ImVec2(float(px->first), float(px->second)), 3.5f, line);
      }
  }
  ImGui::SetNextWindowPos(ImVec2(float(o.width) - 8, 8), ImGuiCond_FirstUseEver, ImVec2(1, 0));
  ImGui::SetNextWindowBgAlpha(0.75f);
  ImGui::Begin("measure", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  if (measuring) ImGui::TextDisabled("click the ground to add a place; Backspace: undo, Delete: clear, M: done");
  const auto km = [](double v) { return v < 10000 ? v : v / 1000; };
  const auto unit = [](double v) { return v < 10000 ? "m" : "km"; };
  for (size_t i = 0; i < m.legs.size(); ++i) {
    const measure::PathLeg& l = m.legs[i];
    ImGui::Text("%zu: %.4g %s geodesic, %.4g %s ground, az %03.0f, %+.1f m", i + 1, km(l.geodesicM), unit(l.geodesicM),
                km(l.surfaceM), unit(l.surfaceM), std::fmod(l.azimuthDeg + 360, 360), l.toHeightM - l.fromHeightM);
  }
  if (m.legs.size() > 1 || m.legs.empty())
    ImGui::Text("%zu places: %.4g %s geodesic, %.4g %s ground", places.size(), km(m.geodesicM), unit(m.geodesicM),
                km(m.surfaceM), unit(m.surfaceM));
  ImGui::End();
}

bool Hud::draw(ViewerModel& model, const render::FrameTiming& last, bool& vsync) {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  furniture(model);  // drawn with the HUD hidden too (set furniture none takes it away)
  measureTool(model);
  bool vsyncToggled = false;
  if (visible) {
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowBgAlpha(0.75f);
    ImGui::Begin("terracast", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    ImGui::PushItemWidth(kItemWidth);
    stats(model, last);
    options(model);
    std::array<char, 256>& go = text_["goto"];
    if (ImGui::InputText("goto", go.data(), go.size(), ImGuiInputTextFlags_EnterReturnsTrue)) {
      try {
        model.gotoText(go.data(), ViewerModel::kGotoRangeM, true);
        message.clear();
      } catch (const std::exception& e) {
        message = e.what();  // bad input: shown here, never a crash
      }
    }
    ImGui::SameLine();
    vsyncToggled = ImGui::Checkbox("vsync", &vsync);
    ImGui::SameLine();
    ImGui::Checkbox("help", &help);
    if (!message.empty()) {
      ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + 300);
      ImGui::TextColored(ImVec4(1, 0.6f, 0.2f, 1), "%s", message.c_str());
      ImGui::PopTextWrapPos();
    }
    ImGui::PopItemWidth();
    ImGui::End();
  }
  if (help) helpOverlay(model);
  ImGui::Render();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  return vsyncToggled;
}

}  // namespace tc::viewer
