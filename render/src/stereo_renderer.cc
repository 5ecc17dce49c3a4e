#include "asv/render/stereo_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <vector>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <fmt/format.h>
#include <opencv2/core.hpp>

#include "asv/core/random.h"
#include "asv/render/gl_context.h"
#include "asv/render/scene_mesh.h"
#include "asv/render/texture.h"

namespace asv::render {

namespace {

constexpr const char* kVertexShader = R"glsl(#version 330 core
layout(location = 0) in vec3 a_position_W;
layout(location = 1) in vec3 a_normal_W;
layout(location = 2) in vec2 a_uv;
uniform mat4 u_clip_from_world;
uniform vec3 u_camera_W;    // camera centre, world frame
uniform vec3 u_to_light_W;  // unit vector towards the light
uniform float u_ambient;
uniform bool u_two_sided;   // planes: light the side the camera sees
out vec2 v_uv;
out float v_shade;
void main() {
  vec3 n = a_normal_W;
  if (u_two_sided && dot(n, u_camera_W - a_position_W) < 0.0) n = -n;
  // Gamma-encoded light; (a * b * c)^g = a^g * b^g * c^g keeps pow() out of
  // the per-pixel work (albedo and texture are stored gamma-encoded).
  v_shade = pow(u_ambient + (1.0 - u_ambient) * max(dot(n, u_to_light_W), 0.0), 1.0 / 2.2);
  v_uv = a_uv;
  gl_Position = u_clip_from_world * vec4(a_position_W, 1.0);
}
)glsl";

// Output: display grey = (albedo * texture * light)^(1 / 2.2), a camera's
// gamma, with each factor already encoded; at least 1 grey level, so a
// drawn surface is never the 0 that means nothing was drawn.
constexpr const char* kFragmentShader = R"glsl(#version 330 core
in vec2 v_uv;
in float v_shade;
uniform sampler2D u_texture;
uniform float u_albedo;
layout(location = 0) out vec4 o_grey;
void main() {
  o_grey = vec4(max(u_albedo * v_shade * texture(u_texture, v_uv).r, 1.0 / 255.0), 0.0, 0.0, 1.0);
}
)glsl";

using ClipControlFn = void (*)(GLenum, GLenum);

Status GlError(const char* where) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return Status::Ok();
  return Status::IoError(fmt::format("OpenGL error 0x{:x} in {}", e, where));
}

Result<GLuint> CompileShader(GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(s, sizeof(log), nullptr, log);
    glDeleteShader(s);
    return Status::IoError(std::string("render shader does not compile: ") + log);
  }
  return s;
}

// 64-bit FNV-1a over raw bytes, for the noise seed of a pose.
std::uint64_t HashBytes(const void* data, std::size_t n, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

struct GpuObject {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei index_count = 0;
  GLuint texture = 0;
  float albedo = 1.f;  // material luminance
  bool two_sided = false;
  bool visible = true;
  Shape shape;
};

}  // namespace

Status RenderOptions::Validate() const {
  ASV_RETURN_IF_ERROR(rig.Validate());
  if (!(near_m > 0 && far_m > near_m && std::isfinite(far_m))) {
    return Status::InvalidInput(fmt::format("render clip range must satisfy 0 < near < far, got {} .. {}", near_m, far_m));
  }
  if (!(noise_stddev >= 0 && noise_stddev < 128)) {
    return Status::InvalidInput(fmt::format("image noise must be in [0, 128) grey levels, got {}", noise_stddev));
  }
  if (threads < 0 || threads > 32) {
    return Status::InvalidInput(fmt::format("render threads must be in [0, 32], got {}", threads));
  }
  if (texture_size < 64 || texture_size > 4096 || (texture_size & (texture_size - 1)) != 0) {
    return Status::InvalidInput(fmt::format("texture size must be a power of two in [64, 4096], got {}", texture_size));
  }
  const int w = rig.camera.width, h = rig.camera.height;
  if (w > 4096 || h > 8192) {
    return Status::InvalidInput(fmt::format("image size {} x {} exceeds the renderer's 4096 x 8192", w, h));
  }
  return Status::Ok();
}

struct StereoRenderer::Impl {
  RenderOptions options;
  std::unique_ptr<GlContext> context;
  GLuint program = 0, fbo = 0, color_rb = 0, depth_rb = 0;
  GLint loc_clip = -1, loc_camera = -1, loc_light = -1, loc_ambient = -1, loc_two_sided = -1,
        loc_albedo = -1, loc_texture = -1;
  bool reversed_z = false;  // glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE) with depth 1 at near
  std::vector<GpuObject> objects;
  std::map<MaterialKind, GLuint> textures;
  Eigen::Vector3f to_light_W;
  float ambient = 0.35f;
  cv::Mat depth_raw;  // CV_32FC1 window depth of the left view

  ~Impl() {
    if (!context || !context->MakeCurrent().ok()) return;
    for (auto& o : objects) {
      glDeleteVertexArrays(1, &o.vao);
      glDeleteBuffers(1, &o.vbo);
      glDeleteBuffers(1, &o.ebo);
    }
    for (auto& [kind, t] : textures) glDeleteTextures(1, &t);
    if (fbo) glDeleteFramebuffers(1, &fbo);
    if (color_rb) glDeleteRenderbuffers(1, &color_rb);
    if (depth_rb) glDeleteRenderbuffers(1, &depth_rb);
    if (program) glDeleteProgram(program);
  }

  Status BuildProgram() {
    auto vs = CompileShader(GL_VERTEX_SHADER, kVertexShader);
    if (!vs.ok()) return vs.status();
    auto fs = CompileShader(GL_FRAGMENT_SHADER, kFragmentShader);
    if (!fs.ok()) return fs.status();
    program = glCreateProgram();
    glAttachShader(program, *vs);
    glAttachShader(program, *fs);
    glLinkProgram(program);
    glDeleteShader(*vs);
    glDeleteShader(*fs);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) return Status::IoError("render shader program does not link");
    loc_clip = glGetUniformLocation(program, "u_clip_from_world");
    loc_camera = glGetUniformLocation(program, "u_camera_W");
    loc_light = glGetUniformLocation(program, "u_to_light_W");
    loc_ambient = glGetUniformLocation(program, "u_ambient");
    loc_two_sided = glGetUniformLocation(program, "u_two_sided");
    loc_albedo = glGetUniformLocation(program, "u_albedo");
    loc_texture = glGetUniformLocation(program, "u_texture");
    return GlError("shader setup");
  }

  Status BuildFramebuffer() {
    const int w = options.rig.camera.width, h = options.rig.camera.height;
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glGenRenderbuffers(1, &color_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, color_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_R8, 2 * w, h);  // left | right side by side
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb);
    glGenRenderbuffers(1, &depth_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, 2 * w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      return Status::IoError("render framebuffer (R8 + 32F depth) is incomplete");
    }
    // Reversed z in [0, 1] when the driver has clip control (llvmpipe does).
    GLint n_ext = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &n_ext);
    bool has_clip_control = false;
    for (GLint i = 0; i < n_ext; ++i) {
      const auto* e = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)));
      if (e && std::strcmp(e, "GL_ARB_clip_control") == 0) has_clip_control = true;
    }
    auto clip_control = reinterpret_cast<ClipControlFn>(context->GetProcAddress("glClipControl"));
    if (has_clip_control && clip_control) {
      clip_control(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
      reversed_z = true;
    }
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(reversed_z ? GL_GREATER : GL_LESS);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glDisable(GL_DITHER);
    depth_raw.create(h, w, CV_32FC1);
    return GlError("framebuffer setup");
  }

  GLuint TextureFor(MaterialKind kind) {
    auto it = textures.find(kind);
    if (it != textures.end()) return it->second;
    const int size = kind == MaterialKind::kSolid ? 64 : options.texture_size;
    const cv::Mat linear = GenerateMaterialTexture(
        kind, DeriveSeed(options.seed, std::string("render/texture/") + MaterialKindName(kind)), size);
    // Gamma-encode the reflectance (see the fragment shader).
    cv::Mat lut(1, 256, CV_8UC1), tex;
    for (int i = 0; i < 256; ++i) lut.at<unsigned char>(i) = cv::saturate_cast<unsigned char>(255.0 * std::pow(i / 255.0, 1.0 / 2.2));
    cv::LUT(linear, lut, tex);
    GLuint t = 0;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, size, size, 0, GL_RED, GL_UNSIGNED_BYTE, tex.data);
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    textures[kind] = t;
    return t;
  }

  Status AddObject(const SceneObject& obj, std::size_t index) {
    MeshOptions mo;
    mo.texture_scale_m = obj.material.texture_scale_m;
    // A different place in the tile per object, so equal materials do not repeat.
    RandomStream rng(DeriveSeed(options.seed, fmt::format("render/uv/{}/{}", index, obj.name)));
    mo.uv_offset = Eigen::Vector2d(rng.Uniform(), rng.Uniform());
    const Mesh mesh = BuildMesh(obj.shape, mo);
    GpuObject g;
    g.shape = obj.shape;
    g.two_sided = obj.shape.type == ShapeType::kPlane;
    g.visible = obj.popup_ttc_s < 0;
    const Eigen::Vector3d& c = obj.material.color;
    g.albedo = static_cast<float>(std::pow(0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z(), 1.0 / 2.2));
    g.texture = TextureFor(obj.material.kind);
    glGenVertexArrays(1, &g.vao);
    glBindVertexArray(g.vao);
    glGenBuffers(1, &g.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(MeshVertex)),
                 mesh.vertices.data(), GL_STATIC_DRAW);
    glGenBuffers(1, &g.ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                 mesh.indices.data(), GL_STATIC_DRAW);
    const auto stride = static_cast<GLsizei>(sizeof(MeshVertex));
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(MeshVertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(MeshVertex, normal)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(MeshVertex, uv)));
    glBindVertexArray(0);
    g.index_count = static_cast<GLsizei>(mesh.indices.size());
    objects.push_back(g);
    return GlError("mesh upload");
  }

  // Column-major clip-from-world matrix of camera T_W_C: the pinhole model
  // u = fx x / z + cx (pixel centres at integers) maps to GL window x = u + 0.5,
  // and image row v to GL row v, so glReadPixels returns rows top first.
  std::array<float, 16> ClipFromWorld(const Transform& T_W_C) const {
    const PinholeCamera& c = options.rig.camera;
    const double w = c.width, h = c.height, n = options.near_m, f = options.far_m;
    Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
    P(0, 0) = 2.0 * c.fx / w;
    P(0, 2) = 2.0 * (c.cx + 0.5) / w - 1.0;
    P(1, 1) = 2.0 * c.fy / h;
    P(1, 2) = 2.0 * (c.cy + 0.5) / h - 1.0;
    if (reversed_z) {  // window depth = a + b / z: 1 at near, 0 at far
      P(2, 2) = -n / (f - n);
      P(2, 3) = n * f / (f - n);
    } else {  // NDC z = A + B / z: -1 at near, 1 at far
      P(2, 2) = (f + n) / (f - n);
      P(2, 3) = -2.0 * f * n / (f - n);
    }
    P(3, 2) = 1.0;
    const Eigen::Matrix4d M = P * T_W_C.inverse().matrix();
    std::array<float, 16> out;
    for (int col = 0; col < 4; ++col) {
      for (int row = 0; row < 4; ++row) out[col * 4 + row] = static_cast<float>(M(row, col));
    }
    return out;
  }

  void DrawView(const Transform& T_W_C, int x_offset) {
    const PinholeCamera& c = options.rig.camera;
    glViewport(x_offset, 0, c.width, c.height);
    const auto M = ClipFromWorld(T_W_C);
    glUniformMatrix4fv(loc_clip, 1, GL_FALSE, M.data());
    const Eigen::Vector3d o = T_W_C.translation();
    glUniform3f(loc_camera, static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z()));
    // Near to far, so the depth test rejects hidden fragments before texturing.
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (objects[i].visible) order.emplace_back(objects[i].shape.SignedDistance(o), i);
    }
    std::sort(order.begin(), order.end());
    for (const auto& [d, i] : order) {
      const GpuObject& g = objects[i];
      glUniform1i(loc_two_sided, g.two_sided ? 1 : 0);
      glUniform1f(loc_albedo, g.albedo);
      glBindTexture(GL_TEXTURE_2D, g.texture);
      glBindVertexArray(g.vao);
      glDrawElements(GL_TRIANGLES, g.index_count, GL_UNSIGNED_INT, nullptr);
    }
  }
};

StereoRenderer::StereoRenderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
StereoRenderer::~StereoRenderer() = default;

Result<std::unique_ptr<StereoRenderer>> StereoRenderer::Create(const Scenario& scenario,
                                                               const RenderOptions& options) {
  ASV_RETURN_IF_ERROR(options.Validate());
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  GlContextOptions co;
  co.threads = options.threads;
  auto ctx = GlContext::Create(co);
  if (!ctx.ok()) return ctx.status();
  impl->context = std::move(ctx).value();
  ASV_RETURN_IF_ERROR(impl->BuildProgram());
  ASV_RETURN_IF_ERROR(impl->BuildFramebuffer());
  const Eigen::Vector3d l = scenario.light_direction.normalized();
  impl->to_light_W = (-l).cast<float>();
  impl->ambient = static_cast<float>(scenario.ambient);
  for (std::size_t i = 0; i < scenario.objects.size(); ++i) {
    ASV_RETURN_IF_ERROR(impl->AddObject(scenario.objects[i], i));
  }
  return std::unique_ptr<StereoRenderer>(new StereoRenderer(std::move(impl)));
}

Result<StereoImages> StereoRenderer::Render(const Transform& T_W_B, bool with_depth, std::uint64_t noise_key) {
  if (!IsValidTransform(T_W_B, 1e-6)) return Status::InvalidInput("render pose T_W_B is not a rigid transform");
  Impl& m = *impl_;
  ASV_RETURN_IF_ERROR(m.context->MakeCurrent());
  const PinholeCamera& cam = m.options.rig.camera;
  const int w = cam.width, h = cam.height;
  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  glViewport(0, 0, 2 * w, h);
  glClearColor(0.f, 0.f, 0.f, 0.f);
  glClearDepth(m.reversed_z ? 0.0 : 1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glUseProgram(m.program);
  glActiveTexture(GL_TEXTURE0);
  glUniform1i(m.loc_texture, 0);
  glUniform3f(m.loc_light, m.to_light_W.x(), m.to_light_W.y(), m.to_light_W.z());
  glUniform1f(m.loc_ambient, m.ambient);
  m.DrawView(T_W_B * m.options.rig.T_B_C0, 0);
  m.DrawView(T_W_B * m.options.rig.T_B_C1(), w);

  StereoImages out;
  out.left.create(h, w, CV_8UC1);
  out.right.create(h, w, CV_8UC1);
  glReadPixels(0, 0, w, h, GL_RED, GL_UNSIGNED_BYTE, out.left.data);
  glReadPixels(w, 0, w, h, GL_RED, GL_UNSIGNED_BYTE, out.right.data);
  if (with_depth) {
    glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, m.depth_raw.data);
    out.depth_m.create(h, w, CV_32FC1);
    const double n = m.options.near_m, f = m.options.far_m;
    const auto* src = m.depth_raw.ptr<float>();
    auto* dst = out.depth_m.ptr<float>();
    const std::size_t count = static_cast<std::size_t>(w) * h;
    if (m.reversed_z) {
      const float a = static_cast<float>(-n / (f - n)), b = static_cast<float>(n * f / (f - n));
      for (std::size_t i = 0; i < count; ++i) dst[i] = src[i] > 0.f ? b / (src[i] - a) : 0.f;
    } else {
      const double A = (f + n) / (f - n), B = -2.0 * f * n / (f - n);
      for (std::size_t i = 0; i < count; ++i) {
        dst[i] = src[i] < 1.f ? static_cast<float>(B / ((2.0 * src[i] - 1.0) - A)) : 0.f;
      }
    }
  }
  ASV_RETURN_IF_ERROR(GlError("render"));

  if (m.options.noise_stddev > 0) {
    std::uint64_t key = DeriveSeed(m.options.seed, "render/image_noise");
    key = HashBytes(&noise_key, sizeof(noise_key), key);
    key = HashBytes(T_W_B.matrix().data(), 16 * sizeof(double), key);
    cv::RNG rng(key);
    cv::Mat noise(h, w, CV_32FC1), grey;
    for (cv::Mat* img : {&out.left, &out.right}) {
      rng.fill(noise, cv::RNG::NORMAL, 0.0, m.options.noise_stddev);
      img->convertTo(grey, CV_32FC1);
      grey += noise;
      grey.convertTo(*img, CV_8UC1);  // rounds and saturates to [0, 255]
    }
  }
  return out;
}

void StereoRenderer::SetObjectVisible(std::size_t i, bool visible) {
  ASV_CHECK(i < impl_->objects.size(), "SetObjectVisible: object index out of range");
  impl_->objects[i].visible = visible;
}

bool StereoRenderer::IsObjectVisible(std::size_t i) const {
  ASV_CHECK(i < impl_->objects.size(), "IsObjectVisible: object index out of range");
  return impl_->objects[i].visible;
}

std::size_t StereoRenderer::object_count() const { return impl_->objects.size(); }
const RenderOptions& StereoRenderer::options() const { return impl_->options; }
std::string StereoRenderer::Description() {
  return impl_->context->Description() + (impl_->reversed_z ? ", reversed float depth" : ", float depth");
}

}  // namespace asv::render
