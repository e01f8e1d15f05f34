#pragma once
// An offscreen OpenGL context through OSMesa (Mesa's llvmpipe software rasteriser): no display,
// no GPU. Legacy fixed-function OpenGL (compatibility profile). Only built with
// LIFTOFF_HAVE_RENDER. Host code only.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/png.hpp"

namespace liftoff::render {

class OsmesaContext {
 public:
  /// RGBA8 colour buffer with a 24-bit depth buffer, width x height pixels. Sets LP_NUM_THREADS
  /// to 2 when the environment leaves it unset (docs/rendering.md). Throws liftoff::Error when
  /// OSMesa cannot create the context.
  OsmesaContext(int width, int height);
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  /// Binds the context and its buffer to the calling thread.
  void make_current();
  /// Waits for the rasteriser (glFinish) and copies the colour buffer into an RGB image, rows
  /// top to bottom.
  ImageRGB8 read_rgb();
  int width() const { return width_; }
  int height() const { return height_; }
  /// GL_RENDERER of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string renderer_name();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_ = 0, height_ = 0;
};

}  // namespace liftoff::render
