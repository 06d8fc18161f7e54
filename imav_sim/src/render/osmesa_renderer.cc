// The OSMesa (llvmpipe) implementation of Renderer.
//
// Per frame: the arena drawn as an ideal pinhole view, read back, and remapped through the lens
// distortion with the sensor noise added (DistortionMap). With motion blur, the sub-frames are
// averaged before the remap. Depth is reversed (1 at the near plane, float).
//
// The static scene is drawn in painter's order (StaticSceneMesh) without a depth buffer, which
// llvmpipe would otherwise clear, test and write on every pixel (a third of the frame's cost);
// only with distractors, which can stand in front of the house or behind it, is depth used.
// The door's and window's frames, the edges every pose estimate is measured on, are painted over
// the wall exactly on the façade plane, blended with their exact pixel coverage (FrameRingMesh):
// subpixel-accurate edges at a fraction of multisampling's cost, which llvmpipe pays on every
// pixel. Nothing of the house or the ground can hide a part of the façade seen from in front of it
// (the bars are culled from behind), so they are painted without a depth test, which also blends
// the door's foot correctly over the ground; distractors come last, depth-tested, in front or not.
// Other edges (house against sky, ground against wall) are not anti-aliased. Seen from outside the
// house, its interior shows only through the door and the window, so in painter's order it is
// drawn only inside the scissor boxes of their images: fragments the hull would paint over anyway
// are most of llvmpipe's work near the house (the depth-buffered path draws it whole). For the same
// reason the ground cells the house hides from the camera are left out (GroundCellHidden). Plain
// surfaces are filled with their colour by glClearTexSubImage, a memset, instead of rasterised:
// the rows whose rays all meet the ground (GroundRows, up to half of a frame; the house is still
// drawn over them, the ground cells not), and the rows that see nothing but the façade's wall
// (FacadeRows, all of them near it) outside the frames' boxes (FrameBoxes), where nothing is
// drawn. The rest is filled with the sky's colour (cheaper than llvmpipe's own clear) and the
// scene drawn in it, region by region. The bytes filled in are the ones llvmpipe writes for the
// sky, the ground and the wall under the frame's lighting, read back from a probe drawn once per
// lighting, so the image is the same to the bit.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/glext.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <optional>

#include "imav_sim/render/distortion_map.h"
#include "imav_sim/render/view_regions.h"
#include "imav_sim/render/scene_mesh.h"
#include "imav_sim/render/sensor_noise.h"
#include "imav_sim/render/shutter_remap.h"
#include "imav_sim/renderer.h"

namespace imav::sim {
namespace {

constexpr double kNear = 0.02;  // metres: closer than the hull lets the lens get to anything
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

// The frames: every fragment's alpha is the share of its pixel's footprint on the façade (a box of
// fwidth(plane) around its centre) inside the outer rectangle but not the opening.
const char* kFrameVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 albedo;
layout(location = 2) in vec4 outer;
layout(location = 3) in vec4 opening;
uniform mat4 world_to_clip;
uniform vec3 towards_sun;
uniform float ambient;
uniform float sun;
uniform float exposure;
flat out vec3 colour;
flat out vec4 outer_rect;
flat out vec4 opening_rect;
out vec2 plane;
void main() {
  gl_Position = world_to_clip * vec4(position, 1.0);
  colour = albedo * (ambient + sun * max(-towards_sun.x, 0.0)) * exposure;  // normal -x
  outer_rect = outer;
  opening_rect = opening;
  plane = position.yz;
}
)";

const char* kFrameFragmentShader = R"(#version 330 core
flat in vec3 colour;
flat in vec4 outer_rect;
flat in vec4 opening_rect;
in vec2 plane;
out vec4 frag;
float Coverage(vec4 r, vec2 lo, vec2 hi, vec2 size) {
  vec2 c = clamp((min(hi, r.yw) - max(lo, r.xz)) / size, 0.0, 1.0);
  return c.x * c.y;
}
void main() {
  vec2 size = max(fwidth(plane), vec2(1e-7));
  vec2 lo = plane - 0.5 * size, hi = plane + 0.5 * size;
  float alpha = Coverage(outer_rect, lo, hi, size) - Coverage(opening_rect, lo, hi, size);
  if (alpha <= 0.0) discard;
  frag = vec4(colour, alpha);
}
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

// A linked program with the lighting uniforms both passes share.
struct Program {
  GLuint id = 0;
  GLint world_to_clip = -1, towards_sun = -1, ambient = -1, sun = -1, exposure = -1;
};

bool LinkProgram(const char* vertex, const char* fragment, Program* program, std::string* error) {
  GLuint vs = 0, fs = 0;
  const bool compiled = CompileShader(GL_VERTEX_SHADER, vertex, &vs, error) &&
                        CompileShader(GL_FRAGMENT_SHADER, fragment, &fs, error);
  if (compiled) {
    program->id = glCreateProgram();
    glAttachShader(program->id, vs);
    glAttachShader(program->id, fs);
    glLinkProgram(program->id);
  }
  glDeleteShader(vs);
  glDeleteShader(fs);
  if (!compiled) return false;
  GLint linked = GL_FALSE;
  glGetProgramiv(program->id, GL_LINK_STATUS, &linked);
  if (linked != GL_TRUE) return SetError(error, "shader program does not link"), false;
  program->world_to_clip = glGetUniformLocation(program->id, "world_to_clip");
  program->towards_sun = glGetUniformLocation(program->id, "towards_sun");
  program->ambient = glGetUniformLocation(program->id, "ambient");
  program->sun = glGetUniformLocation(program->id, "sun");
  program->exposure = glGetUniformLocation(program->id, "exposure");
  return true;
}

// Uses `program` with the view and the lighting of `s`.
void UseProgram(const Program& program, const Eigen::Matrix4f& world_to_clip, const RenderSettings& s) {
  const Eigen::Vector3f towards_sun = (-s.sun_direction.normalized()).cast<float>();
  glUseProgram(program.id);
  glUniformMatrix4fv(program.world_to_clip, 1, GL_FALSE, world_to_clip.data());
  glUniform3fv(program.towards_sun, 1, towards_sun.data());
  glUniform1f(program.ambient, static_cast<float>(s.ambient));
  glUniform1f(program.sun, static_cast<float>(s.sun));
  glUniform1f(program.exposure, static_cast<float>(s.exposure));
}

// The sky's colour as the clear colour.
void ClearToSky(const Arena& arena, const RenderSettings& s) {
  const Eigen::Vector3d sky = (arena.sky_colour * s.exposure).cwiseMin(1.0);
  glClearColor(static_cast<float>(sky.x()), static_cast<float>(sky.y()), static_cast<float>(sky.z()), 1.0f);
}

// Binds `vbo` to `vao` with float attributes of the given sizes, packed in that order.
void DescribeVertices(GLuint vao, GLuint vbo, std::initializer_list<int> sizes, size_t stride) {
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  GLuint index = 0;
  size_t offset = 0;
  for (int size : sizes) {
    glEnableVertexAttribArray(index);
    glVertexAttribPointer(index++, size, GL_FLOAT, GL_FALSE, static_cast<GLsizei>(stride),
                          reinterpret_cast<const void*>(offset));
    offset += size * sizeof(float);
  }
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
  if (!finite_nonneg(s.rolling_shutter_readout) || !finite_nonneg(s.exposure_time)) {
    return SetError(error, "rolling_shutter_readout and exposure_time must be finite and >= 0"), false;
  }
  if (!(s.vignetting >= 0 && s.vignetting < 1)) return SetError(error, "vignetting must be in [0, 1)"), false;
  if (s.image_motion_blur_max_taps != 1 && s.image_motion_blur_max_taps != 2 && s.image_motion_blur_max_taps != 4 &&
      s.image_motion_blur_max_taps != 8) {
    return SetError(error, "image_motion_blur_max_taps must be 1, 2, 4 or 8"), false;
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

// How far a frame's ring must reach beyond its edges: two pixel footprints on the façade at its
// farthest corner, stretched by the obliqueness of the view (footprint = distance / (f cos)).
double RingMargin(const Landmark& lm, const Eigen::Vector3d& camera_in_world, double focal) {
  double margin = 0.0;
  for (const Eigen::Vector3d& corner : lm.outer_corners) {
    const Eigen::Vector3d to_camera = camera_in_world - corner;
    const double distance = to_camera.norm();
    const double cosine = std::max(std::abs(Arena::FacadeNormal().dot(to_camera)) / std::max(distance, 1e-9), 0.05);
    margin = std::max(margin, 2.0 * distance / (focal * cosine));
  }
  return margin;
}

// A scissor box in window pixels (origin bottom left).
struct PixelBox {
  GLint x = 0, y = 0;
  GLsizei width = 0, height = 0;
};

// The boxes of the pinhole view the house's interior can show in: one per façade opening in view,
// none when no opening faces the camera; nullopt (no clipping) when the camera is in or at the
// house, or an opening reaches behind it.
std::optional<std::vector<PixelBox>> InteriorBoxes(const Arena& arena, const PinholeView& p,
                                                   const Eigen::Isometry3d& optical_in_world) {
  constexpr double kClearance = 0.1;  // metres: within this of the hull the near plane may cut it open
  const Eigen::Vector3d camera = optical_in_world.translation();
  const Box& h = arena.house;
  if ((camera.array() > h.min.array() - kClearance).all() && (camera.array() < h.max.array() + kClearance).all()) {
    return std::nullopt;
  }
  std::vector<PixelBox> boxes;
  if (camera.x() >= arena.FacadeX()) return boxes;  // the openings face -x
  const Eigen::Isometry3d world_to_optical = optical_in_world.inverse(Eigen::Isometry);
  for (const Landmark* lm : arena.Landmarks()) {
    const FacadeRect& o = lm->opening;
    double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
    for (const double y : {o.y0, o.y1}) {
      for (const double z : {o.z0, o.z1}) {
        const Eigen::Vector3d c = world_to_optical * Eigen::Vector3d(arena.FacadeX(), y, z);
        if (c.z() <= kNear) return std::nullopt;
        // Window coordinates: x = u + 0.5, y from the bottom = height - 0.5 - v.
        const double wx = p.fx * c.x() / c.z() + p.cx + 0.5, wy = p.height - 0.5 - (p.fy * c.y() / c.z() + p.cy);
        lo_x = std::min(lo_x, wx), hi_x = std::max(hi_x, wx), lo_y = std::min(lo_y, wy), hi_y = std::max(hi_y, wy);
      }
    }
    // Two pixels of margin: fragments are the pixels whose centres the projected opening covers.
    const double x0 = std::max(std::floor(lo_x) - 2, 0.0), x1 = std::min(std::ceil(hi_x) + 2, double(p.width));
    const double y0 = std::max(std::floor(lo_y) - 2, 0.0), y1 = std::min(std::ceil(hi_y) + 2, double(p.height));
    if (x1 > x0 && y1 > y0) {
      boxes.push_back({GLint(x0), GLint(y0), GLsizei(x1 - x0), GLsizei(y1 - y0)});
    }
  }
  return boxes;
}

class OsMesaRenderer final : public Renderer {
 public:
  OsMesaRenderer(const Arena& arena, const CameraModel& camera, DistortionMap map)
      : arena_(arena), camera_(camera), map_(std::move(map)), shutter_(&map_) {}
  ~OsMesaRenderer() override;

  bool Init(std::string* error);
  bool Draw(const Eigen::Isometry3d& optical_in_world, const Eigen::Isometry3d& optical_in_world_start,
            const RenderSettings& settings, int* slot, std::string* error) override;
  void Develop(int slot, const RenderSettings& settings, const FrameEffects& effects, uint64_t noise_seed,
               std::vector<uint8_t>* rgb) override;

 private:
  // The plane the image-space effects follow the parallax of from `optical_in_world`: the façade
  // while the camera is in front of it and faces it.
  std::optional<ScenePlane> ParallaxPlane(const Eigen::Isometry3d& optical_in_world) const;
  bool MakeCurrent(std::string* error);
  void UploadScene(const std::vector<Distractor>& distractors);
  // The vertex ranges [begin, end) of the ground cells the house does not hide, neighbours joined;
  // for the painter's order, with its interior drawn.
  std::vector<std::pair<GLint, GLsizei>> VisibleGround(const Eigen::Isometry3d& optical_in_world) const;
  // The bytes llvmpipe writes for the sky (the clear colour), the ground and the façade's wall
  // under `settings`' lighting, found by drawing them once per lighting: blocks of them are filled
  // in by hand.
  struct LitColours {
    double ambient, sun, exposure;
    Eigen::Vector3d sun_direction;
    std::array<uint8_t, 4> sky, ground, wall;
  };
  const LitColours& Colours(const RenderSettings& settings);
  // `rect` of the colour buffer set to `rgba`, at the cost of a memset.
  void Fill(const PixelRect& rect, const std::array<uint8_t, 4>& rgba);
  // Fills what the view sees of a single plain surface (view_regions.h) with its colour and the rest
  // with the sky's, and says where the scene is still to be drawn: in `regions`, and where the
  // interior is clipped the ground cells only outside `ground_rows`. `interior_clipped`: the
  // painter's order draws the interior only through the openings.
  struct Plan {
    std::vector<PixelBox> regions;
    RowSpan ground_rows;
  };
  Plan FillPlainRegions(const Eigen::Isometry3d& optical_in_world, const RenderSettings& settings,
                        bool interior_clipped, const std::array<double, 2>& margins);
  // Draws the pinhole view and reads it back into `rgba`.
  void DrawPinhole(const Eigen::Isometry3d& optical_in_world, const RenderSettings& settings, uint8_t* rgba);
  bool CheckGl(const char* what, std::string* error);

  Arena arena_;
  CameraModel camera_;
  DistortionMap map_;
  OSMesaContext context_ = nullptr;
  std::vector<uint8_t> default_buffer_ = std::vector<uint8_t>(4 * 4 * 4);  // OSMesa needs one; unused
  Program scene_program_, frame_program_;
  GLuint scene_vao_ = 0, scene_vbo_ = 0, frame_vao_ = 0, frame_vbo_ = 0, probe_vao_ = 0, probe_vbo_ = 0;
  GLuint fbo_ = 0, depth_fbo_ = 0, colour_ = 0, depth_ = 0;  // the colour texture alone, and with depth
  PFNGLCLEARTEXSUBIMAGEPROC clear_tex_sub_image_ = nullptr;
  std::optional<LitColours> colours_;
  GLsizei static_vertices_ = 0, distractor_vertices_ = 0, interior_begin_ = 0, interior_end_ = 0;
  std::optional<std::vector<Distractor>> uploaded_distractors_;
  StaticScene static_scene_;
  std::array<std::vector<uint8_t>, 2> views_;  // the slots: drawn views, RGBA rows bottom-up
  int next_slot_ = 0;
  std::vector<uint8_t> sub_frame_;  // motion blur: one read-back sub-frame
  std::vector<uint16_t> blur_sum_;  // and the sum of them
  std::optional<SensorNoise> noise_;  // Develop's alone
  std::array<Eigen::Isometry3d, 2> drawn_{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};  // each slot's pose
  // Develop's alone: the image-space effects, the vignetting profile and its value, the gains.
  ShutterRemap shutter_;
  double vignetting_ = 0.0;
  std::vector<float> vignette_;
  std::vector<uint16_t> gains_;
  double gains_for_ = -1.0;  // the gain `gains_` was made for (< 0: none yet)
};

OsMesaRenderer::~OsMesaRenderer() {
  if (!context_) return;
  if (MakeCurrent(nullptr)) {
    glDeleteFramebuffers(1, &fbo_);
    glDeleteFramebuffers(1, &depth_fbo_);
    glDeleteTextures(1, &colour_);
    glDeleteRenderbuffers(1, &depth_);
    glDeleteBuffers(1, &scene_vbo_);
    glDeleteBuffers(1, &frame_vbo_);
    glDeleteBuffers(1, &probe_vbo_);
    glDeleteVertexArrays(1, &scene_vao_);
    glDeleteVertexArrays(1, &frame_vao_);
    glDeleteVertexArrays(1, &probe_vao_);
    glDeleteProgram(scene_program_.id);
    glDeleteProgram(frame_program_.id);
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
  // llvmpipe unless the caller chose otherwise: softpipe draws other pixels (platform notes).
  setenv("GALLIUM_DRIVER", "llvmpipe", 0);
  context_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!context_) {
    SetError(error, "OSMesaCreateContextAttribs could not create an OpenGL 4.5 core context (is Mesa's llvmpipe available?)");
    return false;
  }
  if (!MakeCurrent(error)) return false;

  const PinholeView& p = map_.pinhole();
  GLint max_size = 0;
  GLint max_texture = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture);
  max_size = std::min(max_size, max_texture);
  if (p.width > max_size || p.height > max_size) {
    SetError(error, "the pinhole view " + std::to_string(p.width) + "x" + std::to_string(p.height) +
                        " exceeds the texture and renderbuffer limit " + std::to_string(max_size));
    return false;
  }
  if (!LinkProgram(kVertexShader, kFragmentShader, &scene_program_, error) ||
      !LinkProgram(kFrameVertexShader, kFrameFragmentShader, &frame_program_, error)) {
    return false;
  }

  glGenVertexArrays(1, &scene_vao_);
  glGenBuffers(1, &scene_vbo_);
  DescribeVertices(scene_vao_, scene_vbo_, {3, 3, 3}, sizeof(MeshVertex));
  glGenVertexArrays(1, &frame_vao_);
  glGenBuffers(1, &frame_vbo_);
  DescribeVertices(frame_vao_, frame_vbo_, {3, 3, 4, 4}, sizeof(FrameVertex));
  static_scene_ = StaticSceneMesh(arena_);
  // The probe: a face of the ground's normal and colour and one of the façade's over the whole
  // view, given in clip coordinates (drawn with an identity world_to_clip).
  glGenVertexArrays(1, &probe_vao_);
  glGenBuffers(1, &probe_vbo_);
  DescribeVertices(probe_vao_, probe_vbo_, {3, 3, 3}, sizeof(MeshVertex));
  // Their normals and albedos are copied from a ground cell's and a façade piece's own vertices.
  const auto facade = std::find_if(static_scene_.vertices.begin() + static_cast<ptrdiff_t>(static_scene_.interior_end),
                                   static_scene_.vertices.end(), [&](const MeshVertex& v) {
                                     return v.normal[0] == -1.0f && v.position[0] == static_cast<float>(arena_.FacadeX());
                                   });
  if (static_scene_.ground.empty() || facade == static_scene_.vertices.end()) {
    return SetError(error, "the arena has no ground or no façade to draw"), false;
  }
  const MeshVertex* ground = &static_scene_.vertices[static_scene_.ground.front().begin];
  Mesh probe;
  for (const MeshVertex* face : {ground, static_cast<const MeshVertex*>(&*facade)}) {
    for (const Eigen::Vector2f& corner : {Eigen::Vector2f(-1, -1), Eigen::Vector2f(3, -1), Eigen::Vector2f(-1, 3)}) {
      MeshVertex v = *face;
      v.position[0] = corner.x(), v.position[1] = corner.y(), v.position[2] = 0.5f;
      probe.push_back(v);
    }
  }
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(probe.size() * sizeof(MeshVertex)), probe.data(), GL_STATIC_DRAW);

  // A texture, not a renderbuffer, so that blocks of it can be filled by glClearTexSubImage.
  glGenTextures(1, &colour_);
  glBindTexture(GL_TEXTURE_2D, colour_);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, p.width, p.height);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, p.width, p.height);
  // A depth attachment costs llvmpipe time on every tile even with the depth test off.
  for (GLuint* fbo : {&fbo_, &depth_fbo_}) {
    glGenFramebuffers(1, fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, *fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour_, 0);
    if (fbo == &depth_fbo_) glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      return SetError(error, "the framebuffer is incomplete"), false;
    }
  }

  // Core in 4.5, which the context is, but not among libOSMesa's exported symbols: look them up
  // (a null is a broken installation).
  auto clip_control = reinterpret_cast<PFNGLCLIPCONTROLPROC>(OSMesaGetProcAddress("glClipControl"));
  clear_tex_sub_image_ = reinterpret_cast<PFNGLCLEARTEXSUBIMAGEPROC>(OSMesaGetProcAddress("glClearTexSubImage"));
  if (!clip_control || !clear_tex_sub_image_) {
    return SetError(error, "the OpenGL implementation lacks glClipControl or glClearTexSubImage"), false;
  }
  clip_control(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glDepthFunc(GL_GREATER);
  glClearDepth(0.0);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  for (auto& view : views_) view.resize(static_cast<size_t>(p.width) * p.height * 4);
  return CheckGl("initialisation", error);
}

void OsMesaRenderer::UploadScene(const std::vector<Distractor>& distractors) {
  Mesh all = static_scene_.vertices;
  const Mesh boxes = DistractorMesh(distractors);
  all.insert(all.end(), boxes.begin(), boxes.end());
  glBindBuffer(GL_ARRAY_BUFFER, scene_vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(all.size() * sizeof(MeshVertex)), all.data(), GL_STATIC_DRAW);
  static_vertices_ = static_cast<GLsizei>(static_scene_.vertices.size());
  interior_begin_ = static_cast<GLsizei>(static_scene_.interior_begin);
  interior_end_ = static_cast<GLsizei>(static_scene_.interior_end);
  distractor_vertices_ = static_cast<GLsizei>(boxes.size());
  uploaded_distractors_ = distractors;
}

const OsMesaRenderer::LitColours& OsMesaRenderer::Colours(const RenderSettings& s) {
  if (colours_ && colours_->ambient == s.ambient && colours_->sun == s.sun && colours_->exposure == s.exposure &&
      colours_->sun_direction == s.sun_direction) {
    return *colours_;
  }
  // Pixel (0, 0) cleared to the sky, pixels (1, 0) and (2, 0) painted with the ground's and the
  // wall's face, read back.
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, map_.pinhole().width, map_.pinhole().height);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  ClearToSky(arena_, s);
  glClear(GL_COLOR_BUFFER_BIT);  // whole: a scissored clear is drawn, not cleared
  UseProgram(scene_program_, Eigen::Matrix4f::Identity(), s);
  glEnable(GL_SCISSOR_TEST);
  glBindVertexArray(probe_vao_);
  for (int face = 0; face < 2; ++face) {
    glScissor(1 + face, 0, 1, 1);
    glDrawArrays(GL_TRIANGLES, 3 * face, 3);
  }
  glDisable(GL_SCISSOR_TEST);
  std::array<uint8_t, 12> pixels{};
  glReadPixels(0, 0, 3, 1, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  colours_ = LitColours{s.ambient, s.sun, s.exposure, s.sun_direction, {}, {}, {}};
  std::copy(pixels.begin(), pixels.begin() + 4, colours_->sky.begin());
  std::copy(pixels.begin() + 4, pixels.begin() + 8, colours_->ground.begin());
  std::copy(pixels.begin() + 8, pixels.end(), colours_->wall.begin());
  return *colours_;
}

void OsMesaRenderer::Fill(const PixelRect& r, const std::array<uint8_t, 4>& rgba) {
  if (r.x1 <= r.x0 || r.y1 <= r.y0) return;
  clear_tex_sub_image_(colour_, 0, r.x0, r.y0, 0, r.x1 - r.x0, r.y1 - r.y0, 1, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
}

std::vector<std::pair<GLint, GLsizei>> OsMesaRenderer::VisibleGround(const Eigen::Isometry3d& optical_in_world) const {
  std::vector<std::pair<GLint, GLsizei>> runs;  // (first vertex, count)
  for (const StaticScene::GroundCell& cell : static_scene_.ground) {
    if (GroundCellHidden(arena_.house, map_.pinhole(), optical_in_world, kNear, cell.lo, cell.hi)) continue;
    const GLint begin = static_cast<GLint>(cell.begin);
    const GLsizei count = static_cast<GLsizei>(cell.end - cell.begin);
    if (!runs.empty() && runs.back().first + runs.back().second == begin) {
      runs.back().second += count;
    } else {
      runs.emplace_back(begin, count);
    }
  }
  return runs;
}

OsMesaRenderer::Plan OsMesaRenderer::FillPlainRegions(const Eigen::Isometry3d& optical_in_world,
                                                      const RenderSettings& s, bool interior_clipped,
                                                      const std::array<double, 2>& margins) {
  const PinholeView& p = map_.pinhole();
  const LitColours& lit = Colours(s);
  const Eigen::Vector2d half = arena_.ground_size / 2;
  RowSpan ground = GroundRows(p, optical_in_world, kNear, arena_.ground_centre - half, arena_.ground_centre + half);
  // The wall only where the interior is drawn through the openings alone (the frames' boxes hold them).
  const std::optional<std::vector<PixelRect>> frames =
      interior_clipped ? FrameBoxes(arena_, p, optical_in_world, kNear, margins) : std::nullopt;
  const RowSpan wall = frames ? FacadeRows(arena_, p, optical_in_world, kNear) : RowSpan{};
  if (wall.first < wall.last && wall.first < ground.last && ground.first < wall.last) {
    // A ray that meets the wall does so before it can reach the ground: the rows are the wall's.
    const RowSpan below{ground.first, std::min(ground.last, wall.first)}, above{std::max(ground.first, wall.last), ground.last};
    ground = below.last - below.first >= above.last - above.first ? below : above;
    if (ground.last <= ground.first) ground = {};
  }
  Plan plan;
  plan.ground_rows = ground;
  // Ground rows take its colour, wall rows the wall's but in the frames' boxes, the rest the sky's.
  // The house can stand in front of the ground, so only the wall's rows are left out of `regions`.
  std::array<std::pair<RowSpan, const std::array<uint8_t, 4>*>, 2> bands = {{{ground, &lit.ground}, {wall, &lit.wall}}};
  std::sort(bands.begin(), bands.end(), [](const auto& a, const auto& b) { return a.first.first < b.first.first; });
  int row = 0;  // bottom-up, each band its colour and the rows between them the sky's
  for (const auto& [span, colour] : bands) {
    if (span.last <= span.first) continue;
    Fill({0, row, p.width, span.first}, lit.sky);
    Fill({0, span.first, p.width, span.last}, *colour);
    row = span.last;
  }
  Fill({0, row, p.width, p.height}, lit.sky);
  if (wall.last > wall.first) {
    for (const PixelRect& b : *frames) {
      const PixelRect r{b.x0, std::max(b.y0, wall.first), b.x1, std::min(b.y1, wall.last)};
      if (r.x1 <= r.x0 || r.y1 <= r.y0) continue;
      Fill(r, lit.sky);
      plan.regions.push_back({r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0});
    }
  }
  for (const RowSpan& rows : {RowSpan{0, wall.first}, RowSpan{wall.last, p.height}}) {
    if (rows.last > rows.first) plan.regions.push_back({0, rows.first, p.width, rows.last - rows.first});
  }
  return plan;
}

void OsMesaRenderer::DrawPinhole(const Eigen::Isometry3d& optical_in_world, const RenderSettings& s, uint8_t* rgba) {
  const PinholeView& p = map_.pinhole();
  const Eigen::Matrix4f world_to_clip =
      (OpticalToClip(p, kNear) * optical_in_world.inverse(Eigen::Isometry).matrix()).cast<float>();

  const bool depth = distractor_vertices_ > 0;
  const Eigen::Vector3d camera = optical_in_world.translation();
  const double focal = std::min(p.fx, p.fy);
  const auto landmarks = arena_.Landmarks();
  const std::array<double, 2> margins = {RingMargin(*landmarks[0], camera, focal), RingMargin(*landmarks[1], camera, focal)};
  const std::optional<std::vector<PixelBox>> interior =
      depth ? std::nullopt : InteriorBoxes(arena_, p, optical_in_world);
  // Without depth, what sees a single plain surface is filled with its colour and the rest with the
  // sky's, and the scene is drawn only in `regions`. With depth, the sky is a clear.
  Plan plan{{{0, 0, p.width, p.height}}, {}};
  if (depth) {
    glBindFramebuffer(GL_FRAMEBUFFER, depth_fbo_);
    glViewport(0, 0, p.width, p.height);
    ClearToSky(arena_, s);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  } else {
    plan = FillPlainRegions(optical_in_world, s, interior.has_value(), margins);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glViewport(0, 0, p.width, p.height);
    glEnable(GL_SCISSOR_TEST);
  }
  const std::vector<FrameVertex> ring = FrameRingMesh(arena_, margins);
  glBindBuffer(GL_ARRAY_BUFFER, frame_vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(ring.size() * sizeof(FrameVertex)), ring.data(), GL_STREAM_DRAW);
  const std::vector<std::pair<GLint, GLsizei>> ground =
      interior ? VisibleGround(optical_in_world) : std::vector<std::pair<GLint, GLsizei>>{};
  for (const PixelBox& clip : plan.regions) {
    auto scissor = [&clip](const PixelBox& b) {  // `b` within `clip` (no effect with depth: no scissor test)
      const GLint x0 = std::max(b.x, clip.x), y0 = std::max(b.y, clip.y);
      const GLint x1 = std::min(b.x + b.width, clip.x + clip.width), y1 = std::min(b.y + b.height, clip.y + clip.height);
      glScissor(x0, y0, std::max(x1 - x0, 0), std::max(y1 - y0, 0));
    };
    UseProgram(scene_program_, world_to_clip, s);
    glBindVertexArray(scene_vao_);
    if (depth) glEnable(GL_DEPTH_TEST);
    if (!interior) {
      scissor(clip);
      glDrawArrays(GL_TRIANGLES, 0, static_vertices_);
    } else {
      for (const RowSpan& rows : {RowSpan{0, plan.ground_rows.first}, RowSpan{plan.ground_rows.last, p.height}}) {
        if (rows.last <= rows.first) continue;
        scissor({0, rows.first, p.width, rows.last - rows.first});
        for (const auto& [first, count] : ground) glDrawArrays(GL_TRIANGLES, first, count);
      }
      for (const PixelBox& b : *interior) {
        scissor(b);
        glDrawArrays(GL_TRIANGLES, interior_begin_, interior_end_ - interior_begin_);
      }
      scissor(clip);
      glDrawArrays(GL_TRIANGLES, interior_end_, static_vertices_ - interior_end_);
    }
    // The frames over the wall: blended by coverage, neither testing nor writing depth.
    UseProgram(frame_program_, world_to_clip, s);
    glBindVertexArray(frame_vao_);
    glEnable(GL_BLEND);
    glDisable(GL_DEPTH_TEST);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(ring.size()));
    glDisable(GL_BLEND);
  }
  glDisable(GL_SCISSOR_TEST);
  if (depth) {
    glEnable(GL_DEPTH_TEST);
    UseProgram(scene_program_, world_to_clip, s);
    glBindVertexArray(scene_vao_);
    glDrawArrays(GL_TRIANGLES, static_vertices_, distractor_vertices_);
    glDisable(GL_DEPTH_TEST);
  }

  glReadPixels(0, 0, p.width, p.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
}

bool OsMesaRenderer::Draw(const Eigen::Isometry3d& optical_in_world, const Eigen::Isometry3d& optical_in_world_start,
                          const RenderSettings& settings, int* slot, std::string* error) {
  if (!ValidPose(optical_in_world) || !ValidPose(optical_in_world_start)) {
    return SetError(error, "the camera pose must be finite with an orthonormal rotation"), false;
  }
  if (!ValidSettings(settings, error)) return false;
  if (!MakeCurrent(error)) return false;
  if (!uploaded_distractors_ || !SameDistractors(*uploaded_distractors_, settings.distractors)) {
    UploadScene(settings.distractors);
  }

  std::vector<uint8_t>& view = views_[next_slot_];
  const int n = settings.motion_blur_samples;
  if (n == 1) {
    DrawPinhole(optical_in_world, settings, view.data());
  } else {
    sub_frame_.resize(view.size());
    blur_sum_.assign(view.size(), 0);
    for (int k = 0; k < n; ++k) {
      DrawPinhole(Interpolate(optical_in_world_start, optical_in_world, (k + 0.5) / n), settings, sub_frame_.data());
      for (size_t i = 0; i < view.size(); ++i) blur_sum_[i] = static_cast<uint16_t>(blur_sum_[i] + sub_frame_[i]);
    }
    for (size_t i = 0; i < view.size(); ++i) view[i] = static_cast<uint8_t>((blur_sum_[i] + n / 2) / n);
  }
  if (!CheckGl("rendering", error)) return false;
  drawn_[next_slot_] = optical_in_world;
  *slot = next_slot_;
  next_slot_ = 1 - next_slot_;
  return true;
}

std::optional<ScenePlane> OsMesaRenderer::ParallaxPlane(const Eigen::Isometry3d& optical_in_world) const {
  constexpr double kMinDistance = 0.05;  // metres before the façade
  constexpr double kMinFacing = 0.1;     // cosine between the optical axis and the façade's inward normal
  const double x = arena_.FacadeX();
  if (optical_in_world.translation().x() > x - kMinDistance) return std::nullopt;
  if (optical_in_world.linear().col(2).x() < kMinFacing) return std::nullopt;
  return ScenePlane{Eigen::Vector3d::UnitX(), x};
}

void OsMesaRenderer::Develop(int slot, const RenderSettings& settings, const FrameEffects& effects,
                             uint64_t noise_seed, std::vector<uint8_t>* rgb) {
  if (settings.noise_sigma > 0 && (!noise_ || noise_->sigma() != settings.noise_sigma)) {
    noise_.emplace(settings.noise_sigma);
  }
  rgb->resize(static_cast<size_t>(map_.width()) * map_.height() * 3);
  const SensorNoise* noise = settings.noise_sigma > 0 ? &*noise_ : nullptr;
  const bool shutter = settings.rolling_shutter_readout > 0 || (settings.image_motion_blur && settings.exposure_time > 0);
  if (!shutter && !(settings.vignetting > 0) && effects.gain == 1.0) {
    map_.Apply(views_[slot].data(), noise, noise_seed, rgb->data());
    return;
  }
  ShutterFrame frame;
  frame.drawn = drawn_[slot];
  frame.motion = shutter ? effects.motion : nullptr;
  frame.plane = ParallaxPlane(drawn_[slot]);
  frame.readout = settings.rolling_shutter_readout;
  frame.exposure = settings.image_motion_blur ? settings.exposure_time : 0.0;
  frame.max_taps = settings.image_motion_blur_max_taps;
  shutter_.Plan(frame);
  if (settings.vignetting != vignetting_) {
    vignetting_ = settings.vignetting;
    vignette_ = VignettingProfile(camera_, vignetting_);
    gains_for_ = -1.0;
  }
  if (effects.gain != gains_for_) {
    MakeGains(vignette_, effects.gain, static_cast<size_t>(map_.width()) * map_.height(), &gains_);
    gains_for_ = effects.gain;
  }
  shutter_.Apply(views_[slot].data(), gains_.data(), noise, noise_seed, rgb->data());
}

}  // namespace

bool Renderer::Render(const Eigen::Isometry3d& optical_in_world, const Eigen::Isometry3d& optical_in_world_start,
                      const RenderSettings& settings, uint64_t noise_seed, std::vector<uint8_t>* rgb,
                      std::string* error) {
  if (!rgb) return SetError(error, "no output image given"), false;
  int slot = 0;
  if (!Draw(optical_in_world, optical_in_world_start, settings, &slot, error)) return false;
  Develop(slot, settings, noise_seed, rgb);
  return true;
}

int RenderMargin(const RenderSettings& s, double focal, double max_rate) {
  const bool shutter = s.rolling_shutter_readout > 0 || (s.image_motion_blur && s.exposure_time > 0);
  if (!shutter) return 0;
  const double half_window = 0.5 * (s.rolling_shutter_readout + (s.image_motion_blur ? s.exposure_time : 0.0));
  const double pixels = focal * std::tan(std::min(max_rate * half_window, 1.0)) + 2.0;
  return static_cast<int>(std::min(std::ceil(pixels), 64.0));
}

std::unique_ptr<Renderer> MakeOsMesaRenderer(const Arena& arena, const CameraModel& camera, std::string* error) {
  return MakeOsMesaRenderer(arena, camera, RendererOptions{}, error);
}

std::unique_ptr<Renderer> MakeOsMesaRenderer(const Arena& arena, const CameraModel& camera, const RendererOptions& options,
                                             std::string* error) {
  DistortionMap map;
  std::string why;
  if (!DistortionMap::Build(camera, 1.0, &map, &why, options.margin)) {
    SetError(error, why);
    return nullptr;
  }
  auto renderer = std::make_unique<OsMesaRenderer>(arena, camera, std::move(map));
  if (!renderer->Init(error)) return nullptr;
  return renderer;
}

}  // namespace imav::sim
