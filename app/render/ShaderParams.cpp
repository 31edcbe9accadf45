#include "app/render/ShaderParams.h"

#include <cstring>

namespace tc::render {

ParamsBuffer::ParamsBuffer() {
  glCreateBuffers(1, &buffer_);
  glNamedBufferStorage(buffer_, sizeof(ShaderParams), nullptr, GL_DYNAMIC_STORAGE_BIT);
}

ParamsBuffer::~ParamsBuffer() {
  if (buffer_) glDeleteBuffers(1, &buffer_);
}

bool ParamsBuffer::upload(const ShaderParams& p) {
  // Every byte of ShaderParams is a member (the padding is explicit and zeroed), so memcmp
  // compares values.
  if (haveLast_ && std::memcmp(&p, &last_, sizeof p) == 0) {
    ++skipped_;
    return false;
  }
  glNamedBufferSubData(buffer_, 0, sizeof p, &p);
  last_ = p;
  haveLast_ = true;
  ++uploads_;
  return true;
}

void ParamsBuffer::bind() const { glBindBufferBase(GL_UNIFORM_BUFFER, 0, buffer_); }

}  // namespace tc::render
