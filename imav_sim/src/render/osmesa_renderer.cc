// The OSMesa (llvmpipe) implementation of Renderer.
//
// Per frame: the arena drawn as an ideal pinhole view into a 4x multisampled framebuffer (the
// samples give subpixel-accurate edges), resolved, read back, and remapped through the lens
// distortion with the sensor noise added (DistortionMap). With motion blur, the sub-frames are
// averaged before the remap. Depth is reversed (1 at the near plane, float): the frame bars lie
// exactly on the façade plane and win over the wall by a polygon offset, not by moving them.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/glext.h>

#include <Eigen/Geometry>
#include <cmath>
#include <optional>

#include "imav_sim/render/distortion_map.h"
#include "imav_sim/render/scene_mesh.h"
#include "imav_sim/render/sensor_noise.h"
#include "imav_sim/renderer.h"

namespace imav::sim {
namespace {

constexpr double kNear = 0.02;  // metres: closer than the hull lets the lens get to anything
constexpr int kSamples = 4;     // multisampling: edges within 1/8 pixel
constexpr int kMaxBlurSamples = 64;

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 albedo;
uniform mat4 world_to_clip;
uniform vec3 towards_sun;
uniform float ambient;
uniform float sun;
uniform float exposure;
flat out vec3 colour;
void main() {
  gl_Position = world_to_clip * vec4(position, 1.0);
  colour = albedo * (ambient + sun * max(dot(normal, towards_sun), 0.0)) * exposure;
}
)";

const char* kFragmentShader = R"(#version 330 core
flat in vec3 colour;
out vec4 frag;
void main() { frag = vec4(colour, 1.0); }
)";

void SetError(std::string* error, const std::string& message) {
  if (error) *error = "renderer: " + message;
}

bool CompileShader(GLenum type, const char* source, GLuint* shader, std::string* error) {
  *shader = glCreateShader(type);
  glShaderSource(*shader, 1, &source, nullptr);
  glCompileShader(*shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(*shader, GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return true;
  char log[1024] = {0};
  glGetShaderInfoLog(*shader, sizeof(log), nullptr, log);
  SetError(error, std::string("shader does not compile: ") + log);
  return false;
}

// Poses must be rigid: finite, with an orthonormal right-handed rotation.
bool ValidPose(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d r = pose.linear();
  return pose.matrix().allFinite() && (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
         r.determinant() > 0;
}

bool ValidSettings(const RenderSettings& s, std::string* error) {
  auto finite_nonneg = [](double x) { return std::isfinite(x) && x >= 0; };
  if (!finite_nonneg(s.ambient) || !finite_nonneg(s.sun)) return SetError(error, "ambient and sun must be finite and >= 0"), false;
  if (!s.sun_direction.allFinite() || s.sun_direction.norm() < 1e-9) return SetError(error, "sun_direction must be a finite non-zero vector"), false;
  if (!finite_nonneg(s.exposure)) return SetError(error, "exposure must be finite and >= 0"), false;
  if (!finite_nonneg(s.noise_sigma) || s.noise_sigma > SensorNoise::kMaxSigma) {
    return SetError(error, "noise_sigma must be in [0, 64] grey levels"), false;
  }
  if (s.motion_blur_samples < 1 || s.motion_blur_samples > kMaxBlurSamples) {
    return SetError(error, "motion_blur_samples must be in [1, 64]"), false;
  }
  for (const Distractor& d : s.distractors) {
    if (!d.min.allFinite() || !d.max.allFinite() || (d.max - d.min).minCoeff() <= 0 || !d.colour.allFinite() ||
        d.colour.minCoeff() < 0 || d.colour.maxCoeff() > 1) {
      return SetError(error, "a distractor needs finite min < max on every axis and a colour in [0, 1]"), false;
    }
  }
  return true;
}

bool SameDistractors(const std::vector<Distractor>& a, const std::vector<Distractor>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].min != b[i].min || a[i].max != b[i].max || a[i].colour != b[i].colour) return false;
  }
  return true;
}

// The pose a fraction t of the way from `a` to `b`: translation linear, rotation by slerp.
Eigen::Isometry3d Interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(a.linear()).slerp(t, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  out.translation() = (1 - t) * a.translation() + t * b.translation();
  return out;
}

class OsMesaRenderer final : public Renderer {
 public:
  OsMesaRenderer(const Arena& arena, DistortionMap map) : arena_(arena), map_(std::move(map)) {}
  ~OsMesaRenderer() override;

  bool Init(std::string* error);
  bool Render(const Eigen::Isometry3d& optical_in_world, const Eigen::Isometry3d& optical_in_world_start,
              const RenderSettings& settings, uint64_t noise_seed, std::vector<uint8_t>* rgb,
              std::string* error) override;

 private:
  bool MakeCurrent(std::string* error);
  void UploadMesh(const std::vector<Distractor>& distractors);
  void DrawPinhole(const Eigen::Isometry3d& optical_in_world, const RenderSettings& settings);
  bool CheckGl(const char* what, std::string* error);

  Arena arena_;
  DistortionMap map_;
  OSMesaContext context_ = nullptr;
  std::vector<uint8_t> default_buffer_ = std::vector<uint8_t>(4 * 4 * 4);  // OSMesa needs one; unused
  GLuint program_ = 0, vao_ = 0, vbo_ = 0;
  GLuint msaa_fbo_ = 0, msaa_colour_ = 0, msaa_depth_ = 0, resolve_fbo_ = 0, resolve_colour_ = 0;
  GLint u_world_to_clip_ = -1, u_towards_sun_ = -1, u_ambient_ = -1, u_sun_ = -1, u_exposure_ = -1;
  GLsizei bar_vertices_ = 0, other_vertices_ = 0;
  std::optional<std::vector<Distractor>> uploaded_distractors_;
  Mesh static_mesh_, bars_mesh_;
  std::vector<uint8_t> pinhole_;          // one read-back sub-frame
  std::vector<uint16_t> blur_sum_;        // sum of sub-frames
  std::vector<uint8_t> blurred_;          // their average
  std::optional<SensorNoise> noise_;
};

OsMesaRenderer::~OsMesaRenderer() {
  if (!context_) return;
  if (OSMesaGetCurrentContext() == context_ || MakeCurrent(nullptr)) {
    glDeleteFramebuffers(1, &msaa_fbo_);
    glDeleteFramebuffers(1, &resolve_fbo_);
    glDeleteRenderbuffers(1, &msaa_colour_);
    glDeleteRenderbuffers(1, &msaa_depth_);
    glDeleteRenderbuffers(1, &resolve_colour_);
    glDeleteBuffers(1, &vbo_);
    glDeleteVertexArrays(1, &vao_);
    glDeleteProgram(program_);
  }
  OSMesaDestroyContext(context_);
}

bool OsMesaRenderer::MakeCurrent(std::string* error) {
  if (OSMesaGetCurrentContext() == context_) return true;
  if (!OSMesaMakeCurrent(context_, default_buffer_.data(), GL_UNSIGNED_BYTE, 4, 4)) {
    SetError(error, "OSMesaMakeCurrent failed");
    return false;
  }
  return true;
}

bool OsMesaRenderer::CheckGl(const char* what, std::string* error) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return true;
  SetError(error, std::string("OpenGL error ") + std::to_string(e) + " in " + what);
  return false;
}

bool OsMesaRenderer::Init(std::string* error) {
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 4, OSMESA_CONTEXT_MINOR_VERSION, 5, 0};
  context_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!context_) {
    SetError(error, "OSMesaCreateContextAttribs could not create an OpenGL 4.5 core context (is Mesa's llvmpipe available?)");
    return false;
  }
  if (!MakeCurrent(error)) return false;

  const PinholeView& p = map_.pinhole();
  GLint max_size = 0, max_samples = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (p.width > max_size || p.height > max_size) {
    SetError(error, "the pinhole view " + std::to_string(p.width) + "x" + std::to_string(p.height) +
                        " exceeds the renderbuffer limit " + std::to_string(max_size));
    return false;
  }
  if (max_samples < kSamples) {
    SetError(error, "the OpenGL implementation offers " + std::to_string(max_samples) + " samples, 4 are needed");
    return false;
  }

  GLuint vs = 0, fs = 0;
  const bool compiled = CompileShader(GL_VERTEX_SHADER, kVertexShader, &vs, error) &&
                        CompileShader(GL_FRAGMENT_SHADER, kFragmentShader, &fs, error);
  if (compiled) {
    program_ = glCreateProgram();
    glAttachShader(program_, vs);
    glAttachShader(program_, fs);
    glLinkProgram(program_);
  }
  glDeleteShader(vs);
  glDeleteShader(fs);
  if (!compiled) return false;
  GLint linked = GL_FALSE;
  glGetProgramiv(program_, GL_LINK_STATUS, &linked);
  if (linked != GL_TRUE) return SetError(error, "shader program does not link"), false;
  u_world_to_clip_ = glGetUniformLocation(program_, "world_to_clip");
  u_towards_sun_ = glGetUniformLocation(program_, "towards_sun");
  u_ambient_ = glGetUniformLocation(program_, "ambient");
  u_sun_ = glGetUniformLocation(program_, "sun");
  u_exposure_ = glGetUniformLocation(program_, "exposure");

  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  glGenBuffers(1, &vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  for (GLuint i = 0; i < 3; ++i) {
    glEnableVertexAttribArray(i);
    glVertexAttribPointer(i, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex),
                          reinterpret_cast<const void*>(i * 3 * sizeof(float)));
  }
  static_mesh_ = StaticSceneMesh(arena_);
  bars_mesh_ = FrameBarsMesh(arena_);

  glGenRenderbuffers(1, &msaa_colour_);
  glBindRenderbuffer(GL_RENDERBUFFER, msaa_colour_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, kSamples, GL_RGBA8, p.width, p.height);
  glGenRenderbuffers(1, &msaa_depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, kSamples, GL_DEPTH_COMPONENT32F, p.width, p.height);
  glGenFramebuffers(1, &msaa_fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_colour_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    return SetError(error, "the multisampled framebuffer is incomplete"), false;
  }
  glGenRenderbuffers(1, &resolve_colour_);
  glBindRenderbuffer(GL_RENDERBUFFER, resolve_colour_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, p.width, p.height);
  glGenFramebuffers(1, &resolve_fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_colour_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    return SetError(error, "the resolve framebuffer is incomplete"), false;
  }

  // Core in 4.5 but not among libOSMesa's exported symbols: look it up.
  auto clip_control = reinterpret_cast<PFNGLCLIPCONTROLPROC>(OSMesaGetProcAddress("glClipControl"));
  if (!clip_control) return SetError(error, "the OpenGL implementation lacks glClipControl"), false;
  clip_control(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_GREATER);
  glClearDepth(0.0);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glEnable(GL_MULTISAMPLE);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  pinhole_.resize(static_cast<size_t>(p.width) * p.height * 4);
  return CheckGl("initialisation", error);
}

void OsMesaRenderer::UploadMesh(const std::vector<Distractor>& distractors) {
  // Bars first, so the rest can be one draw; the distractors share the walls' material.
  Mesh all = bars_mesh_;
  all.insert(all.end(), static_mesh_.begin(), static_mesh_.end());
  const Mesh boxes = DistractorMesh(distractors);
  all.insert(all.end(), boxes.begin(), boxes.end());
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(all.size() * sizeof(MeshVertex)), all.data(), GL_STATIC_DRAW);
  bar_vertices_ = static_cast<GLsizei>(bars_mesh_.size());
  other_vertices_ = static_cast<GLsizei>(all.size() - bars_mesh_.size());
  uploaded_distractors_ = distractors;
}

void OsMesaRenderer::DrawPinhole(const Eigen::Isometry3d& optical_in_world, const RenderSettings& s) {
  const PinholeView& p = map_.pinhole();
  const Eigen::Matrix4f world_to_clip =
      (OpticalToClip(p, kNear) * optical_in_world.inverse(Eigen::Isometry).matrix()).cast<float>();
  const Eigen::Vector3f towards_sun = (-s.sun_direction.normalized()).cast<float>();
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
  glViewport(0, 0, p.width, p.height);
  const Eigen::Vector3d sky = (arena_.sky_colour * s.exposure).cwiseMin(1.0);
  glClearColor(static_cast<float>(sky.x()), static_cast<float>(sky.y()), static_cast<float>(sky.z()), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glUseProgram(program_);
  glUniformMatrix4fv(u_world_to_clip_, 1, GL_FALSE, world_to_clip.data());
  glUniform3fv(u_towards_sun_, 1, towards_sun.data());
  glUniform1f(u_ambient_, static_cast<float>(s.ambient));
  glUniform1f(u_sun_, static_cast<float>(s.sun));
  glUniform1f(u_exposure_, static_cast<float>(s.exposure));
  glBindVertexArray(vao_);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 4.0f);  // towards the camera, as depth is reversed
  glDrawArrays(GL_TRIANGLES, 0, bar_vertices_);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glDrawArrays(GL_TRIANGLES, bar_vertices_, other_vertices_);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
  glBlitFramebuffer(0, 0, p.width, p.height, 0, 0, p.width, p.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
  glReadPixels(0, 0, p.width, p.height, GL_RGBA, GL_UNSIGNED_BYTE, pinhole_.data());
}

bool OsMesaRenderer::Render(const Eigen::Isometry3d& optical_in_world, const Eigen::Isometry3d& optical_in_world_start,
                            const RenderSettings& settings, uint64_t noise_seed, std::vector<uint8_t>* rgb,
                            std::string* error) {
  if (!rgb) return SetError(error, "no output image given"), false;
  if (!ValidPose(optical_in_world) || !ValidPose(optical_in_world_start)) {
    return SetError(error, "the camera pose must be finite with an orthonormal rotation"), false;
  }
  if (!ValidSettings(settings, error)) return false;
  if (!MakeCurrent(error)) return false;
  if (!uploaded_distractors_ || !SameDistractors(*uploaded_distractors_, settings.distractors)) {
    UploadMesh(settings.distractors);
  }

  const int n = settings.motion_blur_samples;
  const uint8_t* frame = pinhole_.data();
  if (n == 1) {
    DrawPinhole(optical_in_world, settings);
  } else {
    blur_sum_.assign(pinhole_.size(), 0);
    for (int k = 0; k < n; ++k) {
      DrawPinhole(Interpolate(optical_in_world_start, optical_in_world, (k + 0.5) / n), settings);
      for (size_t i = 0; i < pinhole_.size(); ++i) blur_sum_[i] = static_cast<uint16_t>(blur_sum_[i] + pinhole_[i]);
    }
    blurred_.resize(pinhole_.size());
    for (size_t i = 0; i < pinhole_.size(); ++i) blurred_[i] = static_cast<uint8_t>((blur_sum_[i] + n / 2) / n);
    frame = blurred_.data();
  }
  if (!CheckGl("rendering", error)) return false;

  SensorNoise* noise = nullptr;
  if (settings.noise_sigma > 0) {
    if (!noise_ || noise_->sigma() != settings.noise_sigma) noise_.emplace(settings.noise_sigma);
    noise_->Seed(noise_seed);
    noise = &*noise_;
  }
  rgb->resize(static_cast<size_t>(map_.width()) * map_.height() * 3);
  map_.Apply(frame, noise, rgb->data());
  return true;
}

}  // namespace

std::unique_ptr<Renderer> MakeOsMesaRenderer(const Arena& arena, const CameraModel& camera, std::string* error) {
  DistortionMap map;
  std::string why;
  if (!DistortionMap::Build(camera, 1.0, &map, &why)) {
    SetError(error, why);
    return nullptr;
  }
  auto renderer = std::make_unique<OsMesaRenderer>(arena, std::move(map));
  if (!renderer->Init(error)) return nullptr;
  return renderer;
}

}  // namespace imav::sim
