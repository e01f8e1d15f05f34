#include "render/osmesa_context.hpp"

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <cstdlib>
#include <cstring>

#include "solver/error.hpp"

namespace liftoff::render {

struct OsmesaContext::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> rgba;
};

OsmesaContext::OsmesaContext(int width, int height) : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  LIFTOFF_REQUIRE(width >= 1 && height >= 1 && width <= 16384 && height <= 16384,
                  "offscreen image size must be 1 .. 16384 pixels per side");
  // llvmpipe reads its thread count when the first context is made. Its tiles are rasterised
  // independently, so the pixels do not depend on it; we fix it anyway so that timings and
  // bytes are reproduced under the same conditions.
  ::setenv("LP_NUM_THREADS", "2", 0);
  impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!impl_->ctx) throw Error("OSMesa: cannot create an offscreen OpenGL context");
  impl_->rgba.assign(static_cast<std::size_t>(width) * height * 4, 0);
  make_current();
}

OsmesaContext::~OsmesaContext() {
  if (impl_ && impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

void OsmesaContext::make_current() {
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->rgba.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw Error("OSMesa: cannot bind the offscreen buffer (" + std::to_string(width_) + " x " +
                std::to_string(height_) + ")");
}

ImageRGB8 OsmesaContext::read_rgb() {
  glFinish();
  ImageRGB8 img(width_, height_);
  // OSMesa keeps row 0 at the bottom (OSMESA_Y_UP); images have row 0 at the top.
  for (int y = 0; y < height_; ++y) {
    const std::uint8_t* src = &impl_->rgba[static_cast<std::size_t>(height_ - 1 - y) * width_ * 4];
    std::uint8_t* dst = img.at(0, y);
    for (int x = 0; x < width_; ++x) dst[3 * x] = src[4 * x], dst[3 * x + 1] = src[4 * x + 1], dst[3 * x + 2] = src[4 * x + 2];
  }
  return img;
}

std::string OsmesaContext::renderer_name() {
  const GLubyte* s = glGetString(GL_RENDERER);
  return s ? reinterpret_cast<const char*>(s) : "unknown";
}

}  // namespace liftoff::render
