#include "app/render/EglContext.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <vector>

#include "geo/Error.h"

namespace tc::render {

namespace {

EGLContext tryContext(EGLDisplay dpy) {
  if (!eglBindAPI(EGL_OPENGL_API)) return EGL_NO_CONTEXT;
  const EGLint attr[] = {
      EGL_CONTEXT_MAJOR_VERSION,           4,       EGL_CONTEXT_MINOR_VERSION, 5, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext ctx = eglCreateContext(dpy, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attr);
  if (ctx == EGL_NO_CONTEXT) return ctx;
  if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    eglDestroyContext(dpy, ctx);
    return EGL_NO_CONTEXT;
  }
  return ctx;
}

}  // namespace

EglContext::EglContext() {
  struct Candidate {
    EGLDisplay dpy;
    std::string name;
  };
  std::vector<Candidate> candidates;
  if (epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_EXT_device_enumeration") &&
      epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_EXT_platform_device")) {
    EGLDeviceEXT devs[16];
    EGLint n = 0;
    if (eglQueryDevicesEXT(16, devs, &n))
      for (EGLint i = 0; i < n; ++i) {
        EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devs[i], nullptr);
        if (d != EGL_NO_DISPLAY) candidates.push_back({d, "EGL device " + std::to_string(i)});
      }
  }
  candidates.push_back({eglGetDisplay(EGL_DEFAULT_DISPLAY), "EGL default display"});
  if (epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless"))
    candidates.push_back(
        {eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr), "Mesa surfaceless"});
  for (const Candidate& c : candidates) {
    if (c.dpy == EGL_NO_DISPLAY) continue;
    EGLint major = 0, minor = 0;
    if (!eglInitialize(c.dpy, &major, &minor)) continue;
    EGLContext ctx = tryContext(c.dpy);
    if (ctx == EGL_NO_CONTEXT) {
      eglTerminate(c.dpy);
      continue;
    }
    display_ = c.dpy;
    context_ = ctx;
    platform_ = c.name;
    renderer_ = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    version_ = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    return;
  }
  throw Error("EGL: no platform gives an OpenGL 4.5 core context (tried " + std::to_string(candidates.size()) +
              " displays; install Mesa's EGL and GL drivers (scripts/setup.sh), or cast stills with render --backend "
              "cpu)");
}

EglContext::~EglContext() {
  if (display_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }
}

}  // namespace tc::render
