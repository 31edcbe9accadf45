#include "app/render/DisplayTransform.h"

#include <cstdlib>

#include <OpenColorIO/OpenColorIO.h>

#include "geo/Error.h"
#include "geo/InputFile.h"

namespace OCIO = OCIO_NAMESPACE;

namespace tc::render {

struct DisplayTransform::Impl {
  OCIO::ConstCPUProcessorRcPtr cpu;
  OCIO::GpuShaderDescRcPtr shader;
};

namespace {

/// The built-in configuration: a linear sRGB scene-linear space and an sRGB display.
OCIO::ConstConfigRcPtr builtinConfig() {
  OCIO::ConfigRcPtr cfg = OCIO::Config::Create();
  OCIO::ColorSpaceRcPtr lin = OCIO::ColorSpace::Create();
  lin->setName("lin_srgb");
  lin->setFamily("linear");
  lin->setDescription("scene-linear, sRGB / Rec.709 primaries (terracast's working space)");
  cfg->addColorSpace(lin);
  OCIO::ColorSpaceRcPtr srgb = OCIO::ColorSpace::Create();
  srgb->setName("srgb_display");
  srgb->setDescription("sRGB display (IEC 61966-2-1)");
  OCIO::ExponentWithLinearTransformRcPtr curve = OCIO::ExponentWithLinearTransform::Create();
  const double gamma[4] = {2.4, 2.4, 2.4, 1.0}, offset[4] = {0.055, 0.055, 0.055, 0.0};
  curve->setGamma(gamma);
  curve->setOffset(offset);
  curve->setDirection(OCIO::TRANSFORM_DIR_INVERSE);  // forward decodes; the display encodes
  srgb->setTransform(curve, OCIO::COLORSPACE_DIR_FROM_REFERENCE);
  cfg->addColorSpace(srgb);
  cfg->setRole(OCIO::ROLE_SCENE_LINEAR, "lin_srgb");
  cfg->setRole(OCIO::ROLE_DEFAULT, "lin_srgb");
  cfg->addDisplayView("sRGB", "Standard", "srgb_display", "");
  cfg->validate();
  return cfg;
}

}  // namespace

DisplayTransform::DisplayTransform(const DisplayOptions& opt, Use use) : impl_(std::make_unique<Impl>()) {
  std::string path = opt.config;
  if (path.empty())
    if (const char* env = std::getenv("OCIO"); env && *env) path = env;
  OCIO::ConstConfigRcPtr cfg;
  const std::string where = path.empty() ? "built-in OCIO config" : path;
  if (!path.empty()) checkInputPath(path, "OCIO config");  // a FIFO would block CreateFromFile
  try {
    cfg = path.empty() ? builtinConfig() : OCIO::Config::CreateFromFile(path.c_str());
    const std::string display = !opt.display.empty() ? opt.display : cfg->getDefaultDisplay();
    const std::string view = !opt.view.empty() ? opt.view : cfg->getDefaultView(display.c_str());
    std::string input = opt.input;
    if (input.empty()) {
      OCIO::ConstColorSpaceRcPtr cs = cfg->getColorSpace(OCIO::ROLE_SCENE_LINEAR);
      if (!cs) throw Error(where + ": no scene_linear role; name the renderer's space with --ocio-input");
      input = cs->getName();
    }
    if (!cfg->getColorSpace(input.c_str())) throw Error(where + ": no colour space '" + input + "'");
    bool known = false;
    for (int i = 0; i < cfg->getNumDisplays(); ++i) known = known || display == cfg->getDisplay(i);
    if (!known) throw Error(where + ": no display '" + display + "'");
    known = false;
    for (int i = 0; i < cfg->getNumViews(display.c_str()); ++i)
      known = known || view == cfg->getView(display.c_str(), i);
    if (!known) throw Error(where + ": display '" + display + "' has no view '" + view + "'");
    OCIO::ConstProcessorRcPtr proc =
        cfg->getProcessor(input.c_str(), display.c_str(), view.c_str(), OCIO::TRANSFORM_DIR_FORWARD);
    impl_->cpu = proc->getDefaultCPUProcessor();
    impl_->shader = OCIO::GpuShaderDesc::CreateShaderDesc();
    impl_->shader->setLanguage(OCIO::GPU_LANGUAGE_GLSL_4_0);
    impl_->shader->setFunctionName("OCIODisplay");
    impl_->shader->setResourcePrefix("ocio_");
    proc->getDefaultGPUProcessor()->extractGpuShaderInfo(impl_->shader);
    glsl_ = impl_->shader->getShaderText();
    description_ =
        (path.empty() ? std::string("built-in") : path) + ": " + display + " / " + view + " (from " + input + ")";
  } catch (const OCIO::Exception& e) {
    throw Error(where + ": " + e.what());
  }
  if (use == Use::Cpu) return;
  // The LUTs the shader reads, as textures (OCIO's 1D LUTs may come as 2D textures).
  const OCIO::GpuShaderDesc& d = *impl_->shader;
  for (unsigned i = 0; i < d.getNum3DTextures(); ++i) {
    const char *name = nullptr, *sampler = nullptr;
    unsigned edge = 0;
    OCIO::Interpolation interp{};
    d.get3DTexture(i, name, sampler, edge, interp);
    const float* values = nullptr;
    d.get3DTextureValues(i, values);
    Lut l{0, GL_TEXTURE_3D, sampler};
    glCreateTextures(GL_TEXTURE_3D, 1, &l.texture);
    glTextureStorage3D(l.texture, 1, GL_RGB32F, GLsizei(edge), GLsizei(edge), GLsizei(edge));
    glTextureSubImage3D(l.texture, 0, 0, 0, 0, GLsizei(edge), GLsizei(edge), GLsizei(edge), GL_RGB, GL_FLOAT, values);
    const GLint f = interp == OCIO::INTERP_NEAREST ? GL_NEAREST : GL_LINEAR;
    glTextureParameteri(l.texture, GL_TEXTURE_MIN_FILTER, f);
    glTextureParameteri(l.texture, GL_TEXTURE_MAG_FILTER, f);
    for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
      glTextureParameteri(l.texture, w, GL_CLAMP_TO_EDGE);
    luts_.push_back(l);
  }
  for (unsigned i = 0; i < d.getNumTextures(); ++i) {
    const char *name = nullptr, *sampler = nullptr;
    unsigned w = 0, h = 0;
    OCIO::GpuShaderDesc::TextureType channel{};
    OCIO::Interpolation interp{};
    d.getTexture(i, name, sampler, w, h, channel, interp);
    const float* values = nullptr;
    d.getTextureValues(i, values);
    const bool red = channel == OCIO::GpuShaderDesc::TEXTURE_RED_CHANNEL;
    Lut l{0, h > 1 ? GLenum(GL_TEXTURE_2D) : GLenum(GL_TEXTURE_1D), sampler};
    glCreateTextures(l.target, 1, &l.texture);
    if (l.target == GL_TEXTURE_2D) {
      glTextureStorage2D(l.texture, 1, red ? GL_R32F : GL_RGB32F, GLsizei(w), GLsizei(h));
      glTextureSubImage2D(l.texture, 0, 0, 0, GLsizei(w), GLsizei(h), red ? GL_RED : GL_RGB, GL_FLOAT, values);
    } else {
      glTextureStorage1D(l.texture, 1, red ? GL_R32F : GL_RGB32F, GLsizei(w));
      glTextureSubImage1D(l.texture, 0, 0, GLsizei(w), red ? GL_RED : GL_RGB, GL_FLOAT, values);
    }
    const GLint f = interp == OCIO::INTERP_NEAREST ? GL_NEAREST : GL_LINEAR;
    glTextureParameteri(l.texture, GL_TEXTURE_MIN_FILTER, f);
    glTextureParameteri(l.texture, GL_TEXTURE_MAG_FILTER, f);
    glTextureParameteri(l.texture, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(l.texture, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    luts_.push_back(l);
  }
  for (unsigned i = 0; i < d.getNumUniforms(); ++i) {
    OCIO::GpuShaderDesc::UniformData u;
    const char* n = d.getUniform(i, u);
    if (u.m_type != OCIO::UNIFORM_DOUBLE && u.m_type != OCIO::UNIFORM_BOOL)
      throw Error(where + ": the display transform has a uniform of a kind terracast does not set ('" + std::string(n) +
                  "')");
  }
}

DisplayTransform::~DisplayTransform() {
  for (const Lut& l : luts_) glDeleteTextures(1, &l.texture);
}

void DisplayTransform::bind(GLuint program, int firstUnit) const {
  int unit = firstUnit;
  for (const Lut& l : luts_) {
    glBindTextureUnit(GLuint(unit), l.texture);
    glProgramUniform1i(program, glGetUniformLocation(program, l.sampler.c_str()), unit);
    ++unit;
  }
  const OCIO::GpuShaderDesc& d = *impl_->shader;
  for (unsigned i = 0; i < d.getNumUniforms(); ++i) {
    OCIO::GpuShaderDesc::UniformData u;
    const char* n = d.getUniform(i, u);
    const GLint loc = glGetUniformLocation(program, n);
    if (u.m_type == OCIO::UNIFORM_DOUBLE) glProgramUniform1f(program, loc, float(u.m_getDouble()));
    if (u.m_type == OCIO::UNIFORM_BOOL) glProgramUniform1i(program, loc, u.m_getBool() ? 1 : 0);
  }
}

std::array<float, 3> DisplayTransform::applyCpu(const std::array<float, 3>& linear) const {
  float px[3] = {linear[0], linear[1], linear[2]};
  impl_->cpu->applyRGB(px);
  return {px[0], px[1], px[2]};
}

void DisplayTransform::applyCpu(float* rgb, long n) const {
  OCIO::PackedImageDesc img(rgb, n, 1, 3);
  impl_->cpu->apply(img);
}

}  // namespace tc::render
