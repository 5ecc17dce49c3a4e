// The synthetic stereo rig: renders a scenario's scene
// (core/scenario.h) offscreen with OSMesa/llvmpipe from a body pose T_W_B into
// the left and right 8-bit grayscale images of a rectified rig and the metric
// z-depth of the left camera.
//
// Camera model: the projection is built from fx, fy, cx, cy so that a world
// point p lands where PinholeCamera::Project(T_C_W * p) says, with pixel
// centres at integer coordinates (core/camera.h). Depth is linearised from a
// 32-bit float depth buffer (reversed z where glClipControl exists, which
// keeps the error far below 1 mm at 10 m and about 1 mm at 100 m).
//
// Shading: reflectance = material colour luminance (Rec. 709 weights) times the
// material's procedural texture (render/texture.h; bilinear within the
// nearest mipmap level, one tile per texture_scale_m metres), lit by ambient + (1 - ambient) * Lambert of
// the scenario's directional light (planes are lit on the side the camera sees).
// Nothing drawn = 0 grey, 0 depth.
//
// Determinism: the same renderer, pose and noise key give bit-identical images
// (llvmpipe's tiled rasterizer does not depend on the thread count).
// Not thread-safe: one thread renders with one StereoRenderer at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core/mat.hpp>

#include "asv/core/camera.h"
#include "asv/core/pose.h"
#include "asv/core/scenario.h"
#include "asv/core/status.h"

namespace asv::render {

struct RenderOptions {
  StereoRig rig = StereoRig::Default();
  double near_m = 0.05, far_m = 300.0;  // clip distances along the optical axis
  double noise_stddev = 0.0;  // additive Gaussian image noise, grey levels (0: none)
  std::uint64_t seed = 1;     // textures and image noise derive from it
  int threads = 1;            // llvmpipe threads (see gl_context.h: first context wins)
  int texture_size = 1024;    // texels per tile side, power of two in [64, 4096]
  Status Validate() const;
};

struct StereoImages {
  cv::Mat left, right;  // CV_8UC1, rig.camera.height x width
  cv::Mat depth_m;      // CV_32FC1 z-depth of the left camera, metres, 0 = nothing; empty without depth
};

class StereoRenderer {
 public:
  // Builds meshes and textures of every object of `scenario`. Objects with
  // popup_ttc_s >= 0 start hidden (SetObjectVisible shows them).
  static Result<std::unique_ptr<StereoRenderer>> Create(const Scenario& scenario,
                                                        const RenderOptions& options);
  ~StereoRenderer();
  StereoRenderer(const StereoRenderer&) = delete;
  StereoRenderer& operator=(const StereoRenderer&) = delete;

  // Renders the rig at body pose T_W_B. `noise_key` (e.g. the frame index)
  // selects the image noise when noise_stddev > 0: the noise is a function of
  // (seed, noise_key, T_W_B) only. Fails (InvalidInput) for a non-rigid pose.
  Result<StereoImages> Render(const Transform& T_W_B, bool with_depth = true,
                              std::uint64_t noise_key = 0);

  // Pop-up obstacles: shows or hides scenario object `object_index`.
  void SetObjectVisible(std::size_t object_index, bool visible);
  bool IsObjectVisible(std::size_t object_index) const;
  std::size_t object_count() const;

  const RenderOptions& options() const;
  // The OpenGL renderer and version in use (for benchmark reports).
  std::string Description();

 private:
  struct Impl;
  explicit StereoRenderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace asv::render
