// Renderer: OpenGL 3.3 core through libepoxy. One unit mesh per shape, drawn
// instanced with a per-instance model matrix and colour; a depth map from the
// key light for shadows; an offscreen multisampled framebuffer for images.

#include "vdt/render/renderer.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "vdt/core/units.hpp"
#include "vdt/render/current_context.hpp"
#include "vdt/render/shaders.hpp"

namespace vdt::render {
namespace {

// Unit meshes, in the order of their ranges in the shared mesh buffers.
enum MeshIndex : int {
  kBoxMesh = 0,
  kCylinderMesh,
  kSphereMesh,
  kQuadMesh,
  kTriangleMesh,
  kMeshCount
};
// Frames a mesh's GPU buffer is kept without being drawn (a list that
// hides it for a moment does not upload it again).
constexpr int kMeshIdleFrames = 120;
constexpr int kCylinderSegments = 48;
constexpr int kSphereSlices = 48;
constexpr int kSphereStacks = 24;

// One vertex of a unit mesh: position and normal in G.
struct Vertex {
  float position[3];
  float normal[3];
};

// One solid instance as the shaders read it: column-major model matrix
// (G scaled to its size, then placed in W) and sRGB colour.
struct Instance {
  float model[16];
  float color[4];
};
static_assert(sizeof(Instance) == 20 * sizeof(float));

// One line instance: end points in W [m], colour, width [px].
struct LineInstance {
  float p_WA[3];
  float p_WB[3];
  float color[4];
  float width_px;
};
static_assert(sizeof(LineInstance) == 11 * sizeof(float));

// A contiguous run of instances of one mesh in the instance buffer.
struct Range {
  int mesh = kBoxMesh;
  int first = 0;
  int count = 0;
};

// Index range of a unit mesh in the shared index buffer.
struct MeshRange {
  GLsizei index_count = 0;
  std::size_t index_offset = 0;  // [bytes]
};

// Points attributes 0 and 1 (position, normal) at the bound array buffer of
// Vertex.
void point_vertex_attributes() {
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<const void*>(offsetof(Vertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<const void*>(offsetof(Vertex, normal)));
}

// Name of a GL error code.
const char* gl_error_name(GLenum code) {
  switch (code) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default:
      return "unknown GL error";
  }
}

// Throws when GL has recorded an error; `where` names the step.
void check_gl(const char* where) {
  const GLenum code = glGetError();
  if (code != GL_NO_ERROR) {
    // Drain the remaining flags so the next check starts clean.
    while (glGetError() != GL_NO_ERROR) {
    }
    throw std::runtime_error(std::string("OpenGL: ") + gl_error_name(code) + " in " + where);
  }
}

// Compiles one shader stage; throws with the info log.
GLuint compile_shader(GLenum stage, const char* source, const char* name) {
  const GLuint shader = glCreateShader(stage);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    glDeleteShader(shader);
    throw std::runtime_error(std::string("OpenGL: shader ") + name + " does not compile: " + log);
  }
  return shader;
}

// Links a program from a vertex and a fragment shader; throws with the info log.
GLuint link_program(const char* vertex_source, const char* fragment_source, const char* name) {
  const GLuint vertex = compile_shader(GL_VERTEX_SHADER, vertex_source, name);
  GLuint fragment = 0;
  try {
    fragment = compile_shader(GL_FRAGMENT_SHADER, fragment_source, name);
  } catch (...) {
    glDeleteShader(vertex);
    throw;
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vertex);
  glAttachShader(program, fragment);
  glLinkProgram(program);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    glGetProgramInfoLog(program, length, nullptr, log.data());
    glDeleteProgram(program);
    throw std::runtime_error(std::string("OpenGL: program ") + name + " does not link: " + log);
  }
  return program;
}

// Appends a vertex; returns its index.
GLuint add_vertex(std::vector<Vertex>& vertices, const Eigen::Vector3f& p,
                  const Eigen::Vector3f& n) {
  vertices.push_back(Vertex{{p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}});
  return static_cast<GLuint>(vertices.size() - 1);
}

// Unit box [-0.5, 0.5]^3 with flat faces, counter-clockwise seen from outside.
void build_box(std::vector<Vertex>& vertices, std::vector<GLuint>& indices) {
  for (int axis = 0; axis < 3; ++axis) {
    for (const float sign : {1.0f, -1.0f}) {
      // Face normal n, tangents u and v with u x v = n.
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = sign;
      Eigen::Vector3f u = Eigen::Vector3f::Zero();
      u[(axis + 1) % 3] = 1.0f;
      const Eigen::Vector3f v = n.cross(u);
      const GLuint first = add_vertex(vertices, 0.5f * (n - u - v), n);
      add_vertex(vertices, 0.5f * (n + u - v), n);
      add_vertex(vertices, 0.5f * (n + u + v), n);
      add_vertex(vertices, 0.5f * (n - u + v), n);
      indices.insert(indices.end(), {first, first + 1, first + 2, first, first + 2, first + 3});
    }
  }
}

// Unit cylinder: radius 0.5, length 1 along z, centred; smooth side, flat caps.
void build_cylinder(std::vector<Vertex>& vertices, std::vector<GLuint>& indices) {
  // Side: a ring of (bottom, top) pairs, the seam duplicated.
  const GLuint side = static_cast<GLuint>(vertices.size());
  for (int i = 0; i <= kCylinderSegments; ++i) {
    const float angle = static_cast<float>(2.0 * kPi * i / kCylinderSegments);
    const Eigen::Vector3f n(std::cos(angle), std::sin(angle), 0.0f);
    add_vertex(vertices, Eigen::Vector3f(0.5f * n.x(), 0.5f * n.y(), -0.5f), n);
    add_vertex(vertices, Eigen::Vector3f(0.5f * n.x(), 0.5f * n.y(), 0.5f), n);
  }
  for (GLuint i = 0; i < kCylinderSegments; ++i) {
    const GLuint b0 = side + 2 * i;
    const GLuint t0 = b0 + 1;
    const GLuint b1 = b0 + 2;
    const GLuint t1 = b0 + 3;
    indices.insert(indices.end(), {b0, b1, t1, b0, t1, t0});
  }
  // Caps: a centre and a ring each.
  for (const float z : {0.5f, -0.5f}) {
    const Eigen::Vector3f n(0.0f, 0.0f, z > 0.0f ? 1.0f : -1.0f);
    const GLuint center = add_vertex(vertices, Eigen::Vector3f(0.0f, 0.0f, z), n);
    for (int i = 0; i <= kCylinderSegments; ++i) {
      const float angle = static_cast<float>(2.0 * kPi * i / kCylinderSegments);
      add_vertex(vertices, Eigen::Vector3f(0.5f * std::cos(angle), 0.5f * std::sin(angle), z), n);
    }
    for (GLuint i = 0; i < kCylinderSegments; ++i) {
      const GLuint r0 = center + 1 + i;
      if (z > 0.0f) {
        indices.insert(indices.end(), {center, r0, r0 + 1});
      } else {
        indices.insert(indices.end(), {center, r0 + 1, r0});
      }
    }
  }
}

// Unit sphere of radius 0.5: latitude-longitude grid, smooth normals.
void build_sphere(std::vector<Vertex>& vertices, std::vector<GLuint>& indices) {
  const GLuint first = static_cast<GLuint>(vertices.size());
  for (int stack = 0; stack <= kSphereStacks; ++stack) {
    const double latitude = -0.5 * kPi + kPi * stack / kSphereStacks;
    for (int slice = 0; slice <= kSphereSlices; ++slice) {
      const double longitude = 2.0 * kPi * slice / kSphereSlices;
      const Eigen::Vector3f n(static_cast<float>(std::cos(latitude) * std::cos(longitude)),
                              static_cast<float>(std::cos(latitude) * std::sin(longitude)),
                              static_cast<float>(std::sin(latitude)));
      add_vertex(vertices, 0.5f * n, n);
    }
  }
  const GLuint row = kSphereSlices + 1;
  for (GLuint stack = 0; stack < kSphereStacks; ++stack) {
    for (GLuint slice = 0; slice < kSphereSlices; ++slice) {
      const GLuint a = first + stack * row + slice;
      const GLuint c = a + row;
      indices.insert(indices.end(), {a, a + 1, c + 1, a, c + 1, c});
    }
  }
}

// Unit square [-0.5, 0.5]^2 at z = 0, facing +z (the table).
void build_quad(std::vector<Vertex>& vertices, std::vector<GLuint>& indices) {
  const Eigen::Vector3f n = Eigen::Vector3f::UnitZ();
  const GLuint first = add_vertex(vertices, Eigen::Vector3f(-0.5f, -0.5f, 0.0f), n);
  add_vertex(vertices, Eigen::Vector3f(0.5f, -0.5f, 0.0f), n);
  add_vertex(vertices, Eigen::Vector3f(0.5f, 0.5f, 0.0f), n);
  add_vertex(vertices, Eigen::Vector3f(-0.5f, 0.5f, 0.0f), n);
  indices.insert(indices.end(), {first, first + 1, first + 2, first, first + 2, first + 3});
}

// Unit triangle (0, 0, 0), (1, 0, 0), (0, 1, 0) facing +z: an instance's
// model matrix maps its x and y onto two edges and z onto the unit normal, so
// the lit shader's normal (model S^-2 n) is the triangle's own.
void build_triangle(std::vector<Vertex>& vertices, std::vector<GLuint>& indices) {
  const Eigen::Vector3f n = Eigen::Vector3f::UnitZ();
  const GLuint first = add_vertex(vertices, Eigen::Vector3f(0.0f, 0.0f, 0.0f), n);
  add_vertex(vertices, Eigen::Vector3f(1.0f, 0.0f, 0.0f), n);
  add_vertex(vertices, Eigen::Vector3f(0.0f, 1.0f, 0.0f), n);
  indices.insert(indices.end(), {first, first + 1, first + 2});
}

int mesh_of(Shape shape) {
  switch (shape) {
    case Shape::kBox:
      return kBoxMesh;
    case Shape::kCylinder:
      return kCylinderMesh;
    case Shape::kSphere:
      return kSphereMesh;
  }
  return kBoxMesh;
}

// Instance of a unit mesh scaled to `size` [m] and placed at X_WG.
Instance make_instance(const Eigen::Isometry3d& X_WG, const Eigen::Vector3d& size, Rgba color) {
  Instance instance{};
  const Eigen::Matrix4f model =
      (X_WG.matrix() * Eigen::Vector4d(size.x(), size.y(), size.z(), 1.0).asDiagonal())
          .cast<float>();
  std::copy(model.data(), model.data() + 16, instance.model);
  instance.color[0] = color.r;
  instance.color[1] = color.g;
  instance.color[2] = color.b;
  instance.color[3] = color.a;
  return instance;
}

// Instance of the unit triangle mapped onto `triangle` (A at the origin, B
// and C at the ends of x and y, z along its unit normal).
Instance make_triangle_instance(const Triangle& triangle) {
  const Eigen::Vector3d ab = triangle.p_WB - triangle.p_WA, ac = triangle.p_WC - triangle.p_WA;
  const Eigen::Vector3d cross = ab.cross(ac);
  const double area2 = cross.norm();
  Eigen::Matrix4d model = Eigen::Matrix4d::Identity();
  model.block<3, 1>(0, 0) = ab;
  model.block<3, 1>(0, 1) = ac;
  model.block<3, 1>(0, 2) = area2 > 0 ? Eigen::Vector3d(cross / area2) : Eigen::Vector3d::UnitZ();
  model.block<3, 1>(0, 3) = triangle.p_WA;
  Instance instance{};
  const Eigen::Matrix4f model_f = model.cast<float>();
  std::copy(model_f.data(), model_f.data() + 16, instance.model);
  instance.color[0] = triangle.color.r;
  instance.color[1] = triangle.color.g;
  instance.color[2] = triangle.color.b;
  instance.color[3] = 1.0f;
  return instance;
}

// Uploads `data` into `buffer`, growing it (doubling) only when too small.
template <typename T>
void upload(GLuint buffer, std::size_t& capacity_bytes, const std::vector<T>& data) {
  const std::size_t bytes = data.size() * sizeof(T);
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  if (bytes > capacity_bytes) {
    capacity_bytes = std::max(bytes, 2 * capacity_bytes);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(capacity_bytes), nullptr,
                 GL_DYNAMIC_DRAW);
  }
  if (bytes > 0) {
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), data.data());
  }
}

Eigen::Matrix4f to_float(const Eigen::Matrix4d& M) {
  return M.cast<float>();
}

// Uniform locations of a lit program (-1 for those it does not have).
struct LitUniforms {
  GLint view_proj, eye, to_key, to_fill, key, fill, ambient, light_matrix, shadow_map, shadow_texel,
      normal_offset, grid_spacing, grid_color;
};

LitUniforms locate_lit_uniforms(GLuint program) {
  const auto at = [program](const char* name) { return glGetUniformLocation(program, name); };
  return {at("u_view_proj"),  at("u_eye_W"),        at("u_to_key_W"),      at("u_to_fill_W"),
          at("u_key"),        at("u_fill"),         at("u_ambient"),       at("u_light_matrix"),
          at("u_shadow_map"), at("u_shadow_texel"), at("u_normal_offset"), at("u_grid_spacing"),
          at("u_grid_color")};
}

// `source` with `#define name` lines inserted after its #version line.
std::string with_defines(const char* source, const std::vector<const char*>& names) {
  std::string text = source;
  std::string defines;
  for (const char* name : names) {
    defines += std::string("#define ") + name + "\n";
  }
  text.insert(text.find('\n') + 1, defines);
  return text;
}

}  // namespace

// The key light's frame for one picture.
struct LightFrame {
  Eigen::Matrix4d light_matrix = Eigen::Matrix4d::Identity();  // W to the light's clip box
  Eigen::Vector3d to_key_W = Eigen::Vector3d::UnitZ();         // towards the key light
  double texel_world = 0.0;                                    // a shadow-map texel's size [m]
  bool cast_shadows = false;
};

// All GL objects and per-frame scratch space of a Renderer.
struct Renderer::Gpu {
  // Construction, in order (see Renderer::Renderer).
  void link_programs(bool soft_shadows);
  void build_meshes();
  void build_line_buffers();
  void build_shadow_map(int shadow_map_size);
  void create_targets(int msaa_samples);
  // One picture, in order (see Renderer::render).
  void collect_solids(const DrawList& list, const Eigen::Matrix4d& view, const Rgba& highlight);
  void collect_meshes(const DrawList& list);
  void collect_lines(const DrawList& list);
  void upload_and_reset_state();
  void shadow_pass(const LightFrame& light);
  void lit_pass(const DrawList& list, const Camera& camera, const Eigen::Matrix4f& view_proj_f,
                const LightFrame& light, const RenderOptions& options);
  void outline_pass(const Eigen::Matrix4f& view_proj_f, int width, int height,
                    const RenderOptions& options);
  void line_and_translucent_pass(const DrawList& list, const Eigen::Matrix4f& view_proj_f,
                                 int width, int height);

  // Programs and their uniform locations.
  GLuint lit_program = 0;    // solids
  GLuint table_program = 0;  // the table: the lit program with VDT_TABLE
  GLuint shadow_program = 0;
  GLuint outline_program = 0;
  GLuint line_program = 0;
  LitUniforms lit{}, table{};
  GLint shadow_light_matrix = -1;
  GLint outline_view_proj = -1, outline_viewport = -1, outline_width = -1, outline_color = -1;
  GLint line_view_proj = -1, line_viewport = -1;

  // Meshes and instance buffers.
  GLuint solid_vao = 0, mesh_vbo = 0, mesh_ebo = 0, instance_vbo = 0;
  std::array<MeshRange, kMeshCount> meshes{};
  std::size_t instance_capacity = 0;  // [bytes]
  GLuint line_vao = 0, corner_vbo = 0, line_vbo = 0;
  std::size_t line_capacity = 0;  // [bytes]

  // Shadow map of the key light.
  GLuint shadow_fbo = 0, shadow_texture = 0;
  int shadow_size = 1;

  // Offscreen target: multisampled (or not) colour + depth, resolved for reading.
  GLuint draw_fbo = 0, draw_color = 0, draw_depth = 0;
  GLuint resolve_fbo = 0, resolve_color = 0;
  int target_width = 0, target_height = 0, samples = 0;

  // Per-frame scratch space, kept to avoid allocation.
  std::vector<Instance> instances;
  std::vector<LineInstance> line_instances;
  std::vector<std::pair<double, int>> translucent_order;  // (distance behind the eye, solid)
  std::vector<std::pair<double, int>> opaque_order;       // (distance in front of the eye, solid)
  std::vector<Range> opaque;                              // runs of one mesh, nearest first
  std::array<Range, 3> highlighted{};

  // Each mesh's vertex buffer (three vertices a triangle, flat normals, in
  // its frame G), uploaded when a list first shows it and freed after
  // kMeshIdleFrames frames without it; this frame's mesh draws (buffer,
  // instance).
  struct MeshBuffer {
    MeshSolid geometry;  // its owner, vertices and triangles (the key)
    GLuint vao = 0, vbo = 0;
    GLsizei vertex_count = 0;
    int idle = 0;  // frames since one drew it
  };
  std::vector<MeshBuffer> mesh_buffers;
  std::vector<std::pair<int, int>> mesh_draws;
  long meshes_uploaded = 0;
  int mesh_buffer_of(const MeshSolid& mesh);
  void draw_meshes() const;
  Range table_range{}, translucent_range{};
  int opaque_lines = 0;

  ~Gpu() {
    glDeleteProgram(lit_program);
    glDeleteProgram(table_program);
    glDeleteProgram(shadow_program);
    glDeleteProgram(outline_program);
    glDeleteProgram(line_program);
    const GLuint buffers[] = {mesh_vbo, mesh_ebo, instance_vbo, corner_vbo, line_vbo};
    glDeleteBuffers(5, buffers);
    const GLuint arrays[] = {solid_vao, line_vao};
    glDeleteVertexArrays(2, arrays);
    for (const MeshBuffer& b : mesh_buffers) {
      glDeleteBuffers(1, &b.vbo);
      glDeleteVertexArrays(1, &b.vao);
    }
    glDeleteTextures(1, &shadow_texture);
    const GLuint framebuffers[] = {shadow_fbo, draw_fbo, resolve_fbo};
    glDeleteFramebuffers(3, framebuffers);
    const GLuint renderbuffers[] = {draw_color, draw_depth, resolve_color};
    glDeleteRenderbuffers(3, renderbuffers);
  }

  // Points the per-instance attributes at instance `first` of the buffer.
  void bind_instances(int first) const {
    glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
    const std::size_t base = static_cast<std::size_t>(first) * sizeof(Instance);
    for (int column = 0; column < 4; ++column) {
      glVertexAttribPointer(2 + column, 4, GL_FLOAT, GL_FALSE, sizeof(Instance),
                            reinterpret_cast<const void*>(base + column * 4 * sizeof(float)));
    }
    glVertexAttribPointer(6, 4, GL_FLOAT, GL_FALSE, sizeof(Instance),
                          reinterpret_cast<const void*>(base + offsetof(Instance, color)));
  }

  // Draws `count` instances of `mesh` starting at instance `first`.
  void draw(int mesh, int first, int count) const {
    if (count <= 0) {
      return;
    }
    bind_instances(first);
    glDrawElementsInstanced(GL_TRIANGLES, meshes[mesh].index_count, GL_UNSIGNED_INT,
                            reinterpret_cast<const void*>(meshes[mesh].index_offset), count);
  }
  void draw(const Range& range) const { draw(range.mesh, range.first, range.count); }

  // (Re)allocates the offscreen target when its size changes.
  void ensure_target(int width, int height) {
    if (width == target_width && height == target_height) {
      return;
    }
    target_width = width;
    target_height = height;
    // Resolve buffer: plain RGBA8, what glReadPixels reads.
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color);
    // Draw buffer: multisampled colour and depth (or single-sampled when samples <= 1).
    glBindRenderbuffer(GL_RENDERBUFFER, draw_color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, draw_depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, draw_color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, draw_depth);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      target_width = target_height = 0;
      std::ostringstream message;
      message << "OpenGL: offscreen framebuffer " << width << " x " << height << " with " << samples
              << " samples is incomplete (status 0x" << std::hex << status << ")";
      throw std::runtime_error(message.str());
    }
  }
};

// The GL programs and their uniforms.
void Renderer::Gpu::link_programs(bool soft_shadows) {
  Gpu& gpu = *this;
  // Programs: the lit fragment shader in two variants (solids, the table).
  std::vector<const char*> lit_defines;
  if (soft_shadows) {
    lit_defines.push_back("VDT_SOFT_SHADOWS");
  }
  gpu.lit_program =
      link_program(internal::kLitVertexShader,
                   with_defines(internal::kLitFragmentShader, lit_defines).c_str(), "lit");
  lit_defines.push_back("VDT_TABLE");
  gpu.table_program =
      link_program(internal::kLitVertexShader,
                   with_defines(internal::kLitFragmentShader, lit_defines).c_str(), "table");
  gpu.shadow_program =
      link_program(internal::kShadowVertexShader, internal::kShadowFragmentShader, "shadow");
  gpu.outline_program =
      link_program(internal::kOutlineVertexShader, internal::kOutlineFragmentShader, "outline");
  gpu.line_program =
      link_program(internal::kLineVertexShader, internal::kLineFragmentShader, "line");
  gpu.lit = locate_lit_uniforms(gpu.lit_program);
  gpu.table = locate_lit_uniforms(gpu.table_program);
  gpu.shadow_light_matrix = glGetUniformLocation(gpu.shadow_program, "u_light_matrix");
  gpu.outline_view_proj = glGetUniformLocation(gpu.outline_program, "u_view_proj");
  gpu.outline_viewport = glGetUniformLocation(gpu.outline_program, "u_viewport_px");
  gpu.outline_width = glGetUniformLocation(gpu.outline_program, "u_width_px");
  gpu.outline_color = glGetUniformLocation(gpu.outline_program, "u_color");
  gpu.line_view_proj = glGetUniformLocation(gpu.line_program, "u_view_proj");
  gpu.line_viewport = glGetUniformLocation(gpu.line_program, "u_viewport_px");
}

// The unit meshes and the solids' vertex array with its instance buffer.
void Renderer::Gpu::build_meshes() {
  Gpu& gpu = *this;
  // Unit meshes, all in one vertex and one index buffer.
  std::vector<Vertex> vertices;
  std::vector<GLuint> indices;
  using Builder = void (*)(std::vector<Vertex>&, std::vector<GLuint>&);
  const Builder builders[kMeshCount] = {build_box, build_cylinder, build_sphere, build_quad,
                                        build_triangle};
  for (int mesh = 0; mesh < kMeshCount; ++mesh) {
    const std::size_t first_index = indices.size();
    builders[mesh](vertices, indices);
    gpu.meshes[mesh] = {static_cast<GLsizei>(indices.size() - first_index),
                        first_index * sizeof(GLuint)};
  }
  glGenVertexArrays(1, &gpu.solid_vao);
  glBindVertexArray(gpu.solid_vao);
  glGenBuffers(1, &gpu.mesh_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, gpu.mesh_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
               vertices.data(), GL_STATIC_DRAW);
  point_vertex_attributes();
  glGenBuffers(1, &gpu.mesh_ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.mesh_ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(GLuint)),
               indices.data(), GL_STATIC_DRAW);
  // Per-instance model matrix (4 columns) and colour.
  glGenBuffers(1, &gpu.instance_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, gpu.instance_vbo);
  gpu.instance_capacity = 64 * sizeof(Instance);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(gpu.instance_capacity), nullptr,
               GL_DYNAMIC_DRAW);
  for (GLuint location = 2; location <= 6; ++location) {
    glEnableVertexAttribArray(location);
    glVertexAttribDivisor(location, 1);
  }
  gpu.bind_instances(0);
}

// The lines' vertex array and instance buffer.
void Renderer::Gpu::build_line_buffers() {
  Gpu& gpu = *this;
  // Lines: a 4-corner strip per segment, instanced.
  glGenVertexArrays(1, &gpu.line_vao);
  glBindVertexArray(gpu.line_vao);
  const float corners[] = {0.0f, -1.0f, 0.0f, 1.0f, 1.0f, -1.0f, 1.0f, 1.0f};
  glGenBuffers(1, &gpu.corner_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, gpu.corner_vbo);
  glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  glGenBuffers(1, &gpu.line_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, gpu.line_vbo);
  gpu.line_capacity = 64 * sizeof(LineInstance);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(gpu.line_capacity), nullptr,
               GL_DYNAMIC_DRAW);
  const std::pair<GLuint, std::pair<int, std::size_t>> line_attributes[] = {
      {1, {3, offsetof(LineInstance, p_WA)}},
      {2, {3, offsetof(LineInstance, p_WB)}},
      {3, {4, offsetof(LineInstance, color)}},
      {4, {1, offsetof(LineInstance, width_px)}}};
  for (const auto& [location, layout] : line_attributes) {
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, layout.first, GL_FLOAT, GL_FALSE, sizeof(LineInstance),
                          reinterpret_cast<const void*>(layout.second));
    glVertexAttribDivisor(location, 1);
  }
  glBindVertexArray(0);
}

// The key light's shadow map and its framebuffer.
void Renderer::Gpu::build_shadow_map(int shadow_map_size) {
  Gpu& gpu = *this;
  // Shadow map: depth texture compared in the shader (sampler2DShadow, the
  // linear filter giving 2 x 2 PCF a tap). 16 bits are plenty over the light
  // box (a few hundredths of a millimetre) and halve the bytes a lookup pulls
  // through the cache, which is what a software rasteriser's frame time
  // follows. The map's edge is always empty (the box has a margin), so
  // clamping to it reads "lit" beyond the map. A 1 x 1 map when shadows are off.
  gpu.shadow_size = std::max(1, shadow_map_size);
  glGenTextures(1, &gpu.shadow_texture);
  glBindTexture(GL_TEXTURE_2D, gpu.shadow_texture);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT16, gpu.shadow_size, gpu.shadow_size, 0,
               GL_DEPTH_COMPONENT, GL_UNSIGNED_SHORT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glBindTexture(GL_TEXTURE_2D, 0);
  glGenFramebuffers(1, &gpu.shadow_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, gpu.shadow_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, gpu.shadow_texture, 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
  const GLenum shadow_status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (shadow_status != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("OpenGL: shadow framebuffer incomplete");
  }
}

// The offscreen target's objects (storage comes with the first image size).
void Renderer::Gpu::create_targets(int msaa_samples) {
  Gpu& gpu = *this;
  // Offscreen target objects; storage comes with the first image size.
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  gpu.samples = msaa_samples <= 1 ? 0 : std::min(msaa_samples, max_samples);
  glGenFramebuffers(1, &gpu.draw_fbo);
  glGenFramebuffers(1, &gpu.resolve_fbo);
  glGenRenderbuffers(1, &gpu.draw_color);
  glGenRenderbuffers(1, &gpu.draw_depth);
  glGenRenderbuffers(1, &gpu.resolve_color);
}

Renderer::Renderer(RenderOptions options) : options_(std::move(options)) {
  // A current context of at least OpenGL 3.3 is needed.
  const char* version = nullptr;
  if (internal::has_current_gl_context()) {
    version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  }
  if (version == nullptr) {
    throw std::runtime_error("Renderer: no current OpenGL context");
  }
  if (epoxy_gl_version() < 33 || epoxy_is_desktop_gl() == 0) {
    throw std::runtime_error(std::string("Renderer: needs desktop OpenGL 3.3, context is ") +
                             version);
  }
  if (!options_.light_direction_W.allFinite() || !(options_.light_direction_W.norm() > 0.0)) {
    std::ostringstream message;
    message << "Renderer: light_direction_W must be finite and non-zero, got ("
            << options_.light_direction_W.transpose() << ")";
    throw std::invalid_argument(message.str());
  }
  // GL objects exist (and are deleted by ~Gpu) only past the checks above.
  gpu_ = std::make_unique<Gpu>();
  Gpu& gpu = *gpu_;

  gpu.link_programs(options_.soft_shadows);
  gpu.build_meshes();
  gpu.build_line_buffers();
  gpu.build_shadow_map(options_.shadow_map_size);
  gpu.create_targets(options_.msaa_samples);
  check_gl("Renderer construction");
}

Renderer::~Renderer() = default;

long Renderer::meshes_uploaded() const {
  return gpu_->meshes_uploaded;
}

void Renderer::render(const DrawList& list, const Camera& camera, int width, int height) {
  render(list, camera, Viewport{0, 0, width, height});
}

namespace {

// The key light's frame: an ortho box around the opaque solids and their
// shadows on the table (the corners pushed along the light down to z = 0).
LightFrame key_light_frame(const DrawList& list, const RenderOptions& options, int shadow_size) {
  LightFrame frame;
  const Eigen::Vector3d light_W = options.light_direction_W.normalized();
  frame.to_key_W = -light_W;
  Eigen::Vector3d light_x = light_W.unitOrthogonal();
  Eigen::Vector3d light_y = light_W.cross(light_x);
  Eigen::AlignedBox3d casters_W;
  for (const Solid& solid : list.solids) {
    if (!solid.color.translucent()) {
      const Eigen::Vector3d half = 0.5 * solid.size;
      for (int corner = 0; corner < 8; ++corner) {
        casters_W.extend(solid.X_WG * Eigen::Vector3d((corner & 1) ? half.x() : -half.x(),
                                                      (corner & 2) ? half.y() : -half.y(),
                                                      (corner & 4) ? half.z() : -half.z()));
      }
    }
  }
  for (const MeshSolid& mesh : list.meshes) {
    for (const Eigen::Vector3d& p_GV : mesh.vertices_G) {
      casters_W.extend(mesh.X_WG * p_GV);
    }
  }
  for (const Triangle& triangle : list.triangles) {
    casters_W.extend(triangle.p_WA);
    casters_W.extend(triangle.p_WB);
    casters_W.extend(triangle.p_WC);
  }
  frame.cast_shadows = options.shadow_map_size > 0 && !casters_W.isEmpty();
  if (frame.cast_shadows) {
    Eigen::AlignedBox3d box_L;  // in (light_x, light_y, light_W) coordinates
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p_W =
          casters_W.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner));
      box_L.extend(Eigen::Vector3d(p_W.dot(light_x), p_W.dot(light_y), p_W.dot(light_W)));
      if (light_W.z() < -1e-6 && p_W.z() > 0.0) {
        const Eigen::Vector3d q_W = p_W + (-p_W.z() / light_W.z()) * light_W;
        box_L.extend(Eigen::Vector3d(q_W.dot(light_x), q_W.dot(light_y), q_W.dot(light_W)));
      }
    }
    // A little margin so PCF taps at the edges stay inside.
    const Eigen::Vector3d margin = Eigen::Vector3d::Constant(0.02 + 0.02 * box_L.diagonal().norm());
    box_L.extend(box_L.min() - margin);
    box_L.extend(box_L.max() + margin);
    const Eigen::Vector3d scale = 2.0 * box_L.diagonal().cwiseInverse();
    const Eigen::Vector3d offset = -(box_L.min().cwiseProduct(scale)) - Eigen::Vector3d::Ones();
    frame.light_matrix.row(0) << scale.x() * light_x.transpose(), offset.x();
    frame.light_matrix.row(1) << scale.y() * light_y.transpose(), offset.y();
    frame.light_matrix.row(2) << scale.z() * light_W.transpose(), offset.z();
    frame.texel_world = std::max(box_L.diagonal().x(), box_L.diagonal().y()) / shadow_size;
  }
  return frame;
}

}  // namespace

// This frame's solid instances, in runs (see the comment inside).
void Renderer::Gpu::collect_solids(const DrawList& list, const Eigen::Matrix4d& view,
                                   const Rgba& highlight) {
  Gpu& gpu = *this;
  // Sort the solids into runs: opaque ones front to back (so depth testing
  // skips the shading of what nearer ones hide; consecutive solids of one
  // mesh share a draw call), outlined per mesh (drawn again for the
  // outline, in its colour), the table, translucent back to front.
  gpu.instances.clear();
  gpu.opaque_order.clear();
  for (int i = 0; i < static_cast<int>(list.solids.size()); ++i) {
    const Solid& solid = list.solids[i];
    if (!solid.color.translucent()) {
      const double depth = -(view * solid.X_WG.translation().homogeneous()).z();
      gpu.opaque_order.emplace_back(depth, i);
    }
  }
  // Nearest first; ties by list order, so the result is deterministic.
  std::sort(gpu.opaque_order.begin(), gpu.opaque_order.end());
  gpu.opaque.clear();
  for (const auto& [depth, i] : gpu.opaque_order) {
    const Solid& solid = list.solids[i];
    const int mesh = mesh_of(solid.shape);
    if (gpu.opaque.empty() || gpu.opaque.back().mesh != mesh) {
      gpu.opaque.push_back({mesh, static_cast<int>(gpu.instances.size()), 0});
    }
    gpu.instances.push_back(make_instance(solid.X_WG, solid.size, solid.color));
    ++gpu.opaque.back().count;
  }
  // Triangles: one opaque run of the unit triangle (they cast shadows too).
  if (!list.triangles.empty()) {
    gpu.opaque.push_back({kTriangleMesh, static_cast<int>(gpu.instances.size()), 0});
    for (const Triangle& triangle : list.triangles)
      gpu.instances.push_back(make_triangle_instance(triangle));
    gpu.opaque.back().count = static_cast<int>(list.triangles.size());
  }
  for (int mesh = 0; mesh < 3; ++mesh) {
    gpu.highlighted[mesh] = {mesh, static_cast<int>(gpu.instances.size()), 0};
    for (const Solid& solid : list.solids) {
      if (mesh_of(solid.shape) == mesh && solid.outlined()) {
        const Rgba& color = solid.outline.a > 0.0f ? solid.outline : highlight;
        gpu.instances.push_back(make_instance(solid.X_WG, solid.size, color));
        ++gpu.highlighted[mesh].count;
      }
    }
  }
  gpu.table_range = {kQuadMesh, static_cast<int>(gpu.instances.size()), 0};
  if (list.table) {
    const TablePlane& table = *list.table;
    Eigen::Isometry3d X_WTable = Eigen::Isometry3d::Identity();
    X_WTable.translation() << table.center_xy.x(), table.center_xy.y(), 0.0;
    Rgba color = table.color;
    color.a = 1.0f;
    gpu.instances.push_back(
        make_instance(X_WTable, Eigen::Vector3d(table.size_xy.x(), table.size_xy.y(), 1.0), color));
    gpu.table_range.count = 1;
  }
  gpu.translucent_order.clear();
  for (int i = 0; i < static_cast<int>(list.solids.size()); ++i) {
    const Solid& solid = list.solids[i];
    if (solid.color.translucent()) {
      const double depth = -(view * solid.X_WG.translation().homogeneous()).z();
      gpu.translucent_order.emplace_back(depth, i);
    }
  }
  // Farthest first; ties by list order, so the result is deterministic.
  std::sort(gpu.translucent_order.begin(), gpu.translucent_order.end(),
            [](const auto& a, const auto& b) {
              return a.first != b.first ? a.first > b.first : a.second < b.second;
            });
  gpu.translucent_range = {kBoxMesh, static_cast<int>(gpu.instances.size()),
                           static_cast<int>(gpu.translucent_order.size())};
  for (const auto& [depth, i] : gpu.translucent_order) {
    const Solid& solid = list.solids[i];
    gpu.instances.push_back(make_instance(solid.X_WG, solid.size, solid.color));
  }
}

// This frame's line instances.
// The GPU buffer of `mesh`'s geometry: the one kept, or uploaded now.
int Renderer::Gpu::mesh_buffer_of(const MeshSolid& mesh) {
  for (int i = 0; i < static_cast<int>(mesh_buffers.size()); ++i) {
    if (mesh_buffers[i].geometry.same_geometry(mesh)) {
      return i;
    }
  }
  // Three vertices a triangle, each with the triangle's normal (lit flat).
  std::vector<Vertex> vertices;
  vertices.reserve(3 * mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices_G[t[0]];
    const Eigen::Vector3d& b = mesh.vertices_G[t[1]];
    const Eigen::Vector3d& c = mesh.vertices_G[t[2]];
    const Eigen::Vector3f n = (b - a).cross(c - a).normalized().cast<float>();
    for (const Eigen::Vector3d* p : {&a, &b, &c}) {
      vertices.push_back({{static_cast<float>(p->x()), static_cast<float>(p->y()),
                           static_cast<float>(p->z())},
                          {n.x(), n.y(), n.z()}});
    }
  }
  MeshBuffer& buffer = mesh_buffers.emplace_back();
  buffer.geometry = mesh;
  buffer.vertex_count = static_cast<GLsizei>(vertices.size());
  glGenVertexArrays(1, &buffer.vao);
  glBindVertexArray(buffer.vao);
  glGenBuffers(1, &buffer.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, buffer.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
               vertices.data(), GL_STATIC_DRAW);
  point_vertex_attributes();
  // Its pose and colour: one instance of the frame's instance buffer.
  for (GLuint location = 2; location <= 6; ++location) {
    glEnableVertexAttribArray(location);
    glVertexAttribDivisor(location, 1);
  }
  glBindVertexArray(solid_vao);
  ++meshes_uploaded;
  return static_cast<int>(mesh_buffers.size()) - 1;
}

// This frame's meshes: each an instance (its pose, its colour) of its
// geometry's buffer, uploaded only when no earlier frame had it.
void Renderer::Gpu::collect_meshes(const DrawList& list) {
  Gpu& gpu = *this;
  // Buffers no frame drew for kMeshIdleFrames are freed.
  std::erase_if(gpu.mesh_buffers, [](const MeshBuffer& b) {
    if (b.idle >= kMeshIdleFrames) {
      glDeleteBuffers(1, &b.vbo);
      glDeleteVertexArrays(1, &b.vao);
    }
    return b.idle >= kMeshIdleFrames;
  });
  for (MeshBuffer& b : gpu.mesh_buffers) {
    ++b.idle;
  }
  gpu.mesh_draws.clear();
  for (const MeshSolid& mesh : list.meshes) {
    const int buffer = gpu.mesh_buffer_of(mesh);
    gpu.mesh_buffers[buffer].idle = 0;
    gpu.mesh_draws.emplace_back(buffer, static_cast<int>(gpu.instances.size()));
    gpu.instances.push_back(make_instance(mesh.X_WG, Eigen::Vector3d::Ones(), mesh.color));
  }
}

// Draws this frame's meshes with the bound program, then rebinds the solids'
// vertex array.
void Renderer::Gpu::draw_meshes() const {
  if (mesh_draws.empty()) {
    return;
  }
  for (const auto& [buffer, first] : mesh_draws) {
    const MeshBuffer& b = mesh_buffers[buffer];
    glBindVertexArray(b.vao);
    bind_instances(first);
    glDrawArraysInstanced(GL_TRIANGLES, 0, b.vertex_count, 1);
  }
  glBindVertexArray(solid_vao);
}

void Renderer::Gpu::collect_lines(const DrawList& list) {
  Gpu& gpu = *this;
  // Lines: opaque ones first, then translucent ones.
  gpu.line_instances.clear();
  for (const bool translucent : {false, true}) {
    for (const Line& line : list.lines) {
      if (line.color.translucent() != translucent) {
        continue;
      }
      LineInstance instance{};
      for (int k = 0; k < 3; ++k) {
        instance.p_WA[k] = static_cast<float>(line.p_WA[k]);
        instance.p_WB[k] = static_cast<float>(line.p_WB[k]);
      }
      instance.color[0] = line.color.r;
      instance.color[1] = line.color.g;
      instance.color[2] = line.color.b;
      instance.color[3] = line.color.a;
      instance.width_px = line.width_px;
      gpu.line_instances.push_back(instance);
    }
    if (!translucent) {
      gpu.opaque_lines = static_cast<int>(gpu.line_instances.size());
    }
  }
}

// The instances to the GPU and the fixed state the passes rely on.
void Renderer::Gpu::upload_and_reset_state() {
  Gpu& gpu = *this;
  // Upload this frame's instances (the buffers grow only when too small).
  glBindVertexArray(gpu.solid_vao);
  upload(gpu.instance_vbo, gpu.instance_capacity, gpu.instances);
  upload(gpu.line_vbo, gpu.line_capacity, gpu.line_instances);

  // Fixed state the passes rely on (the GUI may have changed it); no scissor
  // test, so the shadow pass clears its whole map.
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_BLEND);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
}

// Pass 1.
void Renderer::Gpu::shadow_pass(const LightFrame& light) {
  Gpu& gpu = *this;
  // Pass 1: the key light's depth map from the opaque solids.
  glBindFramebuffer(GL_FRAMEBUFFER, gpu.shadow_fbo);
  glViewport(0, 0, gpu.shadow_size, gpu.shadow_size);
  glClear(GL_DEPTH_BUFFER_BIT);
  if (light.cast_shadows) {
    glUseProgram(gpu.shadow_program);
    const Eigen::Matrix4f light_f = to_float(light.light_matrix);
    glUniformMatrix4fv(gpu.shadow_light_matrix, 1, GL_FALSE, light_f.data());
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.5f, 2.0f);
    for (const Range& range : gpu.opaque) {
      gpu.draw(range);
    }
    gpu.draw_meshes();
    glDisable(GL_POLYGON_OFFSET_FILL);
  }
}

// Lit solids and the table.
void Renderer::Gpu::lit_pass(const DrawList& list, const Camera& camera,
                             const Eigen::Matrix4f& view_proj_f, const LightFrame& light,
                             const RenderOptions& options) {
  Gpu& gpu = *this;
  // Lit solids and the table.
  const Eigen::Matrix4f light_f = to_float(light.light_matrix);
  const Eigen::Vector3f eye_f = camera.eye.cast<float>();
  const Eigen::Vector3f to_key_f = light.to_key_W.cast<float>();
  Eigen::Vector3d to_fill_W(-light.to_key_W.x(), -light.to_key_W.y(), 0.5);
  to_fill_W.normalize();
  const Eigen::Vector3f to_fill_f = to_fill_W.cast<float>();
  const auto set_lighting = [&](GLuint program, const LitUniforms& u) {
    glUseProgram(program);
    glUniformMatrix4fv(u.view_proj, 1, GL_FALSE, view_proj_f.data());
    glUniform3fv(u.eye, 1, eye_f.data());
    glUniform3fv(u.to_key, 1, to_key_f.data());
    glUniform3fv(u.to_fill, 1, to_fill_f.data());
    glUniform1f(u.key, options.key_strength);
    glUniform1f(u.fill, options.fill_strength);
    glUniform1f(u.ambient, options.ambient_strength);
    glUniformMatrix4fv(u.light_matrix, 1, GL_FALSE, light_f.data());
    glUniform1i(u.shadow_map, 0);
    glUniform2f(u.shadow_texel, 1.0f / gpu.shadow_size, 1.0f / gpu.shadow_size);
    glUniform1f(u.normal_offset, static_cast<float>(1.5 * light.texel_world));
  };
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, gpu.shadow_texture);
  set_lighting(gpu.lit_program, gpu.lit);
  for (const Range& range : gpu.opaque) {
    gpu.draw(range);
  }
  gpu.draw_meshes();
  // The table after the solids on it, so depth testing skips what they hide.
  if (list.table) {
    const TablePlane& table = *list.table;
    const Rgba& grid = table.grid_color;
    set_lighting(gpu.table_program, gpu.table);
    // No grid (spacing <= 0): any spacing, drawn with zero weight.
    const bool has_grid = table.grid_spacing > 0.0;
    glUniform1f(gpu.table.grid_spacing, has_grid ? static_cast<float>(table.grid_spacing) : 1.0f);
    glUniform4f(gpu.table.grid_color, grid.r, grid.g, grid.b, has_grid ? grid.a : 0.0f);
    glDisable(GL_CULL_FACE);
    gpu.draw(gpu.table_range);
    glEnable(GL_CULL_FACE);
  }
}

// Outlines of highlighted solids.
void Renderer::Gpu::outline_pass(const Eigen::Matrix4f& view_proj_f, int width, int height,
                                 const RenderOptions& options) {
  Gpu& gpu = *this;
  // Outlines of highlighted solids: their back faces pushed outwards.
  bool any_highlight = false;
  for (const Range& range : gpu.highlighted) {
    any_highlight = any_highlight || range.count > 0;
  }
  if (any_highlight) {
    // Each outline in its instance's colour, edge band included, without
    // writing depth; then the near-black edge band over its inner part.
    const Rgba& edge = options.outline_edge;
    glUseProgram(gpu.outline_program);
    glUniformMatrix4fv(gpu.outline_view_proj, 1, GL_FALSE, view_proj_f.data());
    glUniform2f(gpu.outline_viewport, static_cast<float>(width), static_cast<float>(height));
    glCullFace(GL_FRONT);
    glDepthMask(GL_FALSE);
    glUniform1f(gpu.outline_width, options.highlight_width_px + options.outline_edge_px);
    glUniform4f(gpu.outline_color, 0.0f, 0.0f, 0.0f, 0.0f);
    for (const Range& range : gpu.highlighted) {
      gpu.draw(range);
    }
    glDepthMask(GL_TRUE);
    if (options.outline_edge_px > 0.0f) {
      glUniform1f(gpu.outline_width, options.outline_edge_px);
      glUniform4f(gpu.outline_color, edge.r, edge.g, edge.b, 1.0f);
      for (const Range& range : gpu.highlighted) {
        gpu.draw(range);
      }
    }
    glCullFace(GL_BACK);
  }
}

// Opaque lines, then translucent solids and lines.
void Renderer::Gpu::line_and_translucent_pass(const DrawList& list,
                                              const Eigen::Matrix4f& view_proj_f, int width,
                                              int height) {
  Gpu& gpu = *this;
  // Opaque lines.
  glUseProgram(gpu.line_program);
  glUniformMatrix4fv(gpu.line_view_proj, 1, GL_FALSE, view_proj_f.data());
  glUniform2f(gpu.line_viewport, static_cast<float>(width), static_cast<float>(height));
  glBindVertexArray(gpu.line_vao);
  glDisable(GL_CULL_FACE);
  if (gpu.opaque_lines > 0) {
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, gpu.opaque_lines);
  }

  // Translucent solids back to front, then translucent lines: blended, depth
  // tested against the opaque ones but not written.
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  glEnable(GL_CULL_FACE);
  if (gpu.translucent_range.count > 0) {
    glBindVertexArray(gpu.solid_vao);
    glUseProgram(gpu.lit_program);
    for (int k = 0; k < gpu.translucent_range.count; ++k) {
      const Solid& solid = list.solids[gpu.translucent_order[k].second];
      gpu.draw(mesh_of(solid.shape), gpu.translucent_range.first + k, 1);
    }
  }
  const int translucent_lines = static_cast<int>(gpu.line_instances.size()) - gpu.opaque_lines;
  if (translucent_lines > 0) {
    glBindVertexArray(gpu.line_vao);
    glUseProgram(gpu.line_program);
    glDisable(GL_CULL_FACE);
    // Instanced attributes start at the first translucent line.
    glBindBuffer(GL_ARRAY_BUFFER, gpu.line_vbo);
    const std::size_t base = static_cast<std::size_t>(gpu.opaque_lines) * sizeof(LineInstance);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(LineInstance),
                          reinterpret_cast<const void*>(base + offsetof(LineInstance, p_WA)));
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, sizeof(LineInstance),
                          reinterpret_cast<const void*>(base + offsetof(LineInstance, p_WB)));
    glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, sizeof(LineInstance),
                          reinterpret_cast<const void*>(base + offsetof(LineInstance, color)));
    glVertexAttribPointer(4, 1, GL_FLOAT, GL_FALSE, sizeof(LineInstance),
                          reinterpret_cast<const void*>(base + offsetof(LineInstance, width_px)));
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, translucent_lines);
    // Back to the first line for the next frame.
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(LineInstance),
                          reinterpret_cast<const void*>(offsetof(LineInstance, p_WA)));
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, sizeof(LineInstance),
                          reinterpret_cast<const void*>(offsetof(LineInstance, p_WB)));
    glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, sizeof(LineInstance),
                          reinterpret_cast<const void*>(offsetof(LineInstance, color)));
    glVertexAttribPointer(4, 1, GL_FLOAT, GL_FALSE, sizeof(LineInstance),
                          reinterpret_cast<const void*>(offsetof(LineInstance, width_px)));
  }
}

void Renderer::render(const DrawList& list, const Camera& camera, const Viewport& viewport,
                      bool clear) {
  const int width = viewport.width;
  const int height = viewport.height;
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("Renderer: image size must be positive, got " +
                                std::to_string(width) + " x " + std::to_string(height));
  }
  if (viewport.x < 0 || viewport.y < 0) {
    throw std::invalid_argument("Renderer: viewport origin must not be negative, got (" +
                                std::to_string(viewport.x) + ", " + std::to_string(viewport.y) +
                                ")");
  }
  Gpu& gpu = *gpu_;
  // Camera matrices (these throw for a bad camera before any GL state changes).
  const Eigen::Matrix4d view_proj =
      camera.projection_matrix(static_cast<double>(width) / height) * camera.view_matrix();
  const Eigen::Matrix4d view = camera.view_matrix();

  gpu.collect_solids(list, view, options_.highlight_color);
  gpu.collect_meshes(list);
  gpu.collect_lines(list);

  // Remember the caller's framebuffer and viewport.
  GLint caller_framebuffer = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &caller_framebuffer);
  GLint caller_read_framebuffer = 0;
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &caller_read_framebuffer);
  GLint caller_viewport[4] = {0, 0, 0, 0};
  glGetIntegerv(GL_VIEWPORT, caller_viewport);
  GLint caller_scissor[4] = {0, 0, 0, 0};
  glGetIntegerv(GL_SCISSOR_BOX, caller_scissor);
  const GLboolean caller_scissor_test = glIsEnabled(GL_SCISSOR_TEST);

  gpu.upload_and_reset_state();
  const LightFrame light = key_light_frame(list, options_, gpu.shadow_size);
  gpu.shadow_pass(light);

  // Pass 2: the caller's framebuffer, cleared to the background.
  // The clear is kept to the viewport by the scissor box; the rest of the
  // framebuffer (a GUI's panels, say) is left as it is.
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(caller_framebuffer));
  glViewport(viewport.x, viewport.y, width, height);
  if (clear) {
    glEnable(GL_SCISSOR_TEST);
    glScissor(viewport.x, viewport.y, width, height);
    const Rgba& background = options_.background;
    glClearColor(background.r, background.g, background.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
  }

  const Eigen::Matrix4f view_proj_f = to_float(view_proj);
  gpu.lit_pass(list, camera, view_proj_f, light, options_);
  gpu.outline_pass(view_proj_f, width, height, options_);
  gpu.line_and_translucent_pass(list, view_proj_f, width, height);

  // Leave blending off, depth writes on, and the caller's framebuffers and viewport.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(caller_read_framebuffer));
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE);
  glBindVertexArray(0);
  glUseProgram(0);
  glViewport(caller_viewport[0], caller_viewport[1], caller_viewport[2], caller_viewport[3]);
  glScissor(caller_scissor[0], caller_scissor[1], caller_scissor[2], caller_scissor[3]);
  if (caller_scissor_test == GL_TRUE) {
    glEnable(GL_SCISSOR_TEST);
  } else {
    glDisable(GL_SCISSOR_TEST);
  }
}

Image Renderer::render_to_image(const DrawList& list, const Camera& camera, int width, int height) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    throw std::invalid_argument("Renderer: image size must be in 1..16384, got " +
                                std::to_string(width) + " x " + std::to_string(height));
  }
  Gpu& gpu = *gpu_;
  gpu.ensure_target(width, height);

  // Draw into the offscreen target, restoring the caller's framebuffers after.
  GLint caller_draw = 0;
  GLint caller_read = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &caller_draw);
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &caller_read);
  glBindFramebuffer(GL_FRAMEBUFFER, gpu.draw_fbo);
  render(list, camera, width, height);

  // Resolve the samples, then read bottom-up rows and flip them.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, gpu.draw_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, gpu.resolve_fbo);
  glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, gpu.resolve_fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  Image image;
  image.width = width;
  image.height = height;
  image.rgba.resize(static_cast<std::size_t>(width) * height * 4);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(caller_draw));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(caller_read));
  check_gl("render_to_image");
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  for (int y = 0; y < height / 2; ++y) {
    std::swap_ranges(image.rgba.begin() + static_cast<std::ptrdiff_t>(y * row),
                     image.rgba.begin() + static_cast<std::ptrdiff_t>((y + 1) * row),
                     image.rgba.begin() + static_cast<std::ptrdiff_t>((height - 1 - y) * row));
  }
  return image;
}

}  // namespace vdt::render
