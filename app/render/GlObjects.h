#pragma once
// Move-only RAII owners for the few GL object kinds terracast uses (GL 4.5 DSA).

#include <epoxy/gl.h>

#include <utility>

namespace tc::render {

template <void (*Delete)(GLuint)>
class GlHandle {
 public:
  GlHandle() = default;
  explicit GlHandle(GLuint id) : id_(id) {}
  GlHandle(GlHandle&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  GlHandle& operator=(GlHandle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  ~GlHandle() { reset(); }
  GLuint get() const { return id_; }
  void reset() {
    if (id_) Delete(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

inline void deleteTexture(GLuint id) { glDeleteTextures(1, &id); }
inline void deleteProgram(GLuint id) { glDeleteProgram(id); }
inline void deleteQuery(GLuint id) { glDeleteQueries(1, &id); }

using GlTexture = GlHandle<deleteTexture>;
using GlProgram = GlHandle<deleteProgram>;
using GlQuery = GlHandle<deleteQuery>;

inline GlTexture createTexture(GLenum target) {
  GLuint id = 0;
  glCreateTextures(target, 1, &id);
  return GlTexture(id);
}

}  // namespace tc::render
