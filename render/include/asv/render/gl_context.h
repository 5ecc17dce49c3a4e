// An offscreen OpenGL context on OSMesa (Mesa's llvmpipe software rasterizer),
// owned RAII. The render module draws into its own framebuffer objects, so the
// context's default framebuffer is a 1 x 1 placeholder.
//
// Threads: llvmpipe reads LP_NUM_THREADS once, when the first OSMesa context of
// the process creates its screen. Create() sets LP_NUM_THREADS from
// `GlContextOptions::threads` before that, so the first context in a process
// decides the rasterizer thread count for every later one (a process that needs
// another count must be a new process; bench/ does that with fork()).
//
// A context is current on one thread at a time; MakeCurrent() binds it to the
// calling thread. Not thread-safe: use one context per thread.
#pragma once

#include <memory>
#include <string>

#include "asv/core/status.h"

struct osmesa_context;  // OSMesaContext, kept out of this header

namespace asv::render {

struct GlContextOptions {
  // llvmpipe rasterizer threads (LP_NUM_THREADS), 0 = rasterize on the calling
  // thread, at most 32 (llvmpipe's limit LP_MAX_THREADS).
  int threads = 1;
  Status Validate() const;
};

class GlContext {
 public:
  // Creates an OpenGL 3.3 core-profile context. Fails (IoError) when OSMesa
  // cannot create one.
  static Result<std::unique_ptr<GlContext>> Create(const GlContextOptions& options);

  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;
  ~GlContext();

  // Binds the context to the calling thread (a no-op when it already is).
  Status MakeCurrent();
  // GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) / 4.5 (Core Profile)".
  std::string Description();
  // An OpenGL entry point by name, or nullptr (for functions newer than 3.3).
  void* GetProcAddress(const char* name) const;

 private:
  GlContext() = default;
  osmesa_context* ctx_ = nullptr;
  unsigned char placeholder_[4] = {0, 0, 0, 0};  // the 1 x 1 RGBA default framebuffer
};

}  // namespace asv::render
