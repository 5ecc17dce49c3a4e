#include "asv/render/gl_context.h"

#include <cstdlib>
#include <string>

#include <GL/osmesa.h>
#include <fmt/format.h>

namespace asv::render {

Status GlContextOptions::Validate() const {
  if (threads < 0 || threads > 32) {
    return Status::InvalidInput(fmt::format("render threads must be in [0, 32], got {}", threads));
  }
  return Status::Ok();
}

Result<std::unique_ptr<GlContext>> GlContext::Create(const GlContextOptions& options) {
  ASV_RETURN_IF_ERROR(options.Validate());
  // Read by llvmpipe when the first context of the process creates its screen.
  ::setenv("LP_NUM_THREADS", std::to_string(options.threads).c_str(), 1);
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  std::unique_ptr<GlContext> c(new GlContext());
  c->ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (c->ctx_ == nullptr) {
    return Status::IoError("OSMesa could not create an OpenGL 3.3 core context (is libosmesa6 llvmpipe installed?)");
  }
  ASV_RETURN_IF_ERROR(c->MakeCurrent());
  return c;
}

GlContext::~GlContext() {
  if (ctx_ != nullptr) OSMesaDestroyContext(ctx_);
}

Status GlContext::MakeCurrent() {
  if (OSMesaGetCurrentContext() == ctx_) return Status::Ok();
  if (!OSMesaMakeCurrent(ctx_, placeholder_, GL_UNSIGNED_BYTE, 1, 1)) {
    return Status::IoError("OSMesaMakeCurrent failed");
  }
  return Status::Ok();
}

std::string GlContext::Description() {
  if (!MakeCurrent().ok()) return "unavailable";
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return fmt::format("{} / {}", renderer ? renderer : "?", version ? version : "?");
}

void* GlContext::GetProcAddress(const char* name) const {
  return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
}

}  // namespace asv::render
