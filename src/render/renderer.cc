#include "posesynth/render/renderer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <meshoptimizer.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <sstream>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

constexpr double kNearMm = 10.0;
constexpr double kFarMm = 10000.0;
constexpr float kDefaultGrey = 0.7f;

// Context creation and destruction touch Mesa's process-wide state (the
// screen shared by all OSMesa contexts); they are serialised.
std::mutex& ContextMutex() {
  static std::mutex mutex;
  return mutex;
}

// Object coordinates, camera z, label and colour in one pass (multiple render
// targets). The camera point is affine in the object point, so
// perspective-correct interpolation gives, at each pixel centre, the exact
// surface point seen there and its exact camera z.
constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position_mm;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 color;
uniform mat4 model_view;
uniform mat4 projection;
out vec3 object_point_mm;
out vec3 camera_point_mm;
out vec3 camera_normal;
out vec3 vertex_color;
void main() {
  vec4 camera_point = model_view * vec4(position_mm, 1.0);
  object_point_mm = position_mm;
  camera_point_mm = camera_point.xyz;
  camera_normal = mat3(model_view) * normal;
  vertex_color = color;
  gl_Position = projection * camera_point;
}
)";

// The light arrays hold ShadingOptions::kMaxLights = 4 lights.
static_assert(ShadingOptions::kMaxLights == 4);
constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 object_point_mm;
in vec3 camera_point_mm;
in vec3 camera_normal;
in vec3 vertex_color;
uniform uint label;
uniform vec3 ambient;
uniform int num_lights;
uniform vec3 towards_light[4];
uniform vec3 light_rgb[4];
layout(location = 0) out vec4 out_object_coordinates;
layout(location = 1) out float out_depth;
layout(location = 2) out uint out_label;
layout(location = 3) out vec4 out_color;
void main() {
  out_object_coordinates = vec4(object_point_mm, 1.0);
  out_depth = camera_point_mm.z;
  out_label = label;
  vec3 n = camera_normal;
  float length_n = length(n);
  n = length_n > 1e-12 ? n / length_n : -normalize(camera_point_mm);
  if (dot(n, camera_point_mm) > 0.0) n = -n;
  vec3 shade = ambient;
  for (int k = 0; k < num_lights; ++k) {
    shade += light_rgb[k] * max(dot(n, towards_light[k]), 0.0);
  }
  out_color = vec4(clamp(vertex_color * shade, 0.0, 1.0), 1.0);
}
)";

GLuint CompileShader(GLenum type, const char* source) {
  GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    std::array<char, 4096> log{};
    glGetShaderInfoLog(shader, log.size(), nullptr, log.data());
    glDeleteShader(shader);
    throw Error(std::string("Renderer: shader compilation failed: ") +
                log.data());
  }
  return shader;
}

GLuint LinkProgram() {
  GLuint vertex = CompileShader(GL_VERTEX_SHADER, kVertexShader);
  GLuint fragment = CompileShader(GL_FRAGMENT_SHADER, kFragmentShader);
  GLuint program = glCreateProgram();
  glAttachShader(program, vertex);
  glAttachShader(program, fragment);
  glLinkProgram(program);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    std::array<char, 4096> log{};
    glGetProgramInfoLog(program, log.size(), nullptr, log.data());
    glDeleteProgram(program);
    throw Error(std::string("Renderer: shader linking failed: ") + log.data());
  }
  return program;
}

void CheckGlError(const char* where) {
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) {
    std::ostringstream message;
    message << "Renderer: OpenGL error 0x" << std::hex << error << " in "
            << where;
    throw Error(message.str());
  }
}

// The projection of the class comment, column-major for OpenGL.
std::array<float, 16> ProjectionMatrix(const Camera& camera,
                                       const RenderWindow& window) {
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 2.0 * camera.fx() / window.width;
  p(0, 2) = 2.0 * (camera.cx() - window.x0 + 0.5) / window.width - 1.0;
  p(1, 1) = 2.0 * camera.fy() / window.height;
  p(1, 2) = 2.0 * (camera.cy() - window.y0 + 0.5) / window.height - 1.0;
  p(2, 2) = (kFarMm + kNearMm) / (kFarMm - kNearMm);
  p(2, 3) = -2.0 * kFarMm * kNearMm / (kFarMm - kNearMm);
  p(3, 2) = 1.0;
  std::array<float, 16> result;
  Eigen::Map<Eigen::Matrix4f>(result.data()) = p.cast<float>();
  return result;
}

std::array<float, 16> ModelViewMatrix(const Pose& pose) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = pose.rotation();
  m.topRightCorner<3, 1>() = pose.translation_mm();
  std::array<float, 16> result;
  Eigen::Map<Eigen::Matrix4f>(result.data()) = m.cast<float>();
  return result;
}

std::vector<Eigen::Vector3f> AreaWeightedNormals(const Mesh& mesh) {
  std::vector<Eigen::Vector3f> normals(mesh.vertices_mm.size(),
                                       Eigen::Vector3f::Zero());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3f& a = mesh.vertices_mm[t[0]];
    const Eigen::Vector3f& b = mesh.vertices_mm[t[1]];
    const Eigen::Vector3f& c = mesh.vertices_mm[t[2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);  // |n| = 2 area
    for (int k = 0; k < 3; ++k) normals[t[k]] += n;
  }
  for (Eigen::Vector3f& n : normals) {
    const float norm = n.norm();
    if (norm > 0.0f) n /= norm;
  }
  return normals;
}

void ValidateMesh(const Mesh& mesh) {
  const size_t num_vertices = mesh.vertices_mm.size();
  std::ostringstream problem;
  if (num_vertices == 0 || mesh.triangles.empty()) {
    problem << "mesh has " << num_vertices << " vertices and "
            << mesh.triangles.size() << " triangles";
  } else if (!mesh.normals.empty() && mesh.normals.size() != num_vertices) {
    problem << mesh.normals.size() << " normals for " << num_vertices
            << " vertices";
  } else if (!mesh.colors.empty() && mesh.colors.size() != num_vertices) {
    problem << mesh.colors.size() << " colours for " << num_vertices
            << " vertices";
  } else {
    for (size_t i = 0; i < mesh.triangles.size(); ++i) {
      const Eigen::Vector3i& t = mesh.triangles[i];
      if (t.minCoeff() < 0 || t.maxCoeff() >= static_cast<int>(num_vertices)) {
        problem << "triangle " << i << " has vertex index out of [0, "
                << num_vertices << ")";
        break;
      }
    }
    for (size_t i = 0; problem.tellp() == 0 && i < num_vertices; ++i) {
      if (!mesh.vertices_mm[i].allFinite()) {
        problem << "vertex " << i << " is not finite";
      }
    }
  }
  if (problem.tellp() != 0) {
    throw Error("Renderer::AddMesh: " + problem.str());
  }
}

}  // namespace

struct Renderer::Impl {
  struct GpuMesh {
    GLuint vertex_array = 0;
    GLuint vertex_buffer = 0;
    GLuint index_buffer = 0;
    GLsizei num_indices = 0;
  };

  int max_width = 0;
  int max_height = 0;
  OSMesaContext context = nullptr;
  // OSMesaMakeCurrent needs a default framebuffer; all drawing goes to fbo.
  std::array<unsigned char, 4> default_buffer{};
  GLuint program = 0;
  GLint model_view_location = -1;
  GLint projection_location = -1;
  GLint label_location = -1;
  GLint ambient_location = -1;
  GLint num_lights_location = -1;
  GLint towards_light_location = -1;
  GLint light_rgb_location = -1;
  GLuint fbo = 0;
  // Object coordinates (RGBA32F), depth (R32F), label (R16UI), colour
  // (RGBA8), then the depth buffer.
  std::array<GLuint, 5> renderbuffers{};
  std::vector<GpuMesh> meshes;

  void MakeCurrent() {
    if (!OSMesaMakeCurrent(context, default_buffer.data(), GL_UNSIGNED_BYTE, 1,
                           1)) {
      throw Error("Renderer: OSMesaMakeCurrent failed");
    }
  }

  void CreateContext() {
    const int attributes[] = {OSMESA_FORMAT,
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
    std::lock_guard<std::mutex> lock(ContextMutex());
    context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (context == nullptr) {
      throw Error(
          "Renderer: OSMesa could not create an OpenGL 3.3 core context "
          "(needs Mesa's OSMesa with the llvmpipe driver, libosmesa6)");
    }
  }

  void CreateFramebuffer() {
    GLint max_renderbuffer_size = 0, max_draw_buffers = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_renderbuffer_size);
    glGetIntegerv(GL_MAX_DRAW_BUFFERS, &max_draw_buffers);
    if (max_width > max_renderbuffer_size ||
        max_height > max_renderbuffer_size || max_draw_buffers < 4) {
      std::ostringstream message;
      message << "Renderer: " << max_width << "x" << max_height
              << " exceeds the OpenGL limits (renderbuffer size "
              << max_renderbuffer_size << ", draw buffers " << max_draw_buffers
              << ")";
      throw Error(message.str());
    }
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glGenRenderbuffers(renderbuffers.size(), renderbuffers.data());
    const std::array<GLenum, 5> formats = {GL_RGBA32F, GL_R32F, GL_R16UI,
                                           GL_RGBA8, GL_DEPTH_COMPONENT32F};
    for (size_t i = 0; i < renderbuffers.size(); ++i) {
      glBindRenderbuffer(GL_RENDERBUFFER, renderbuffers[i]);
      glRenderbufferStorage(GL_RENDERBUFFER, formats[i], max_width, max_height);
      const GLenum attachment =
          i < 4 ? GL_COLOR_ATTACHMENT0 + i : GL_DEPTH_ATTACHMENT;
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER,
                                renderbuffers[i]);
    }
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      std::ostringstream message;
      message << "Renderer: framebuffer incomplete (status 0x" << std::hex
              << status << ")";
      throw Error(message.str());
    }
    const std::array<GLenum, 4> draw_buffers = {
        GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
        GL_COLOR_ATTACHMENT3};
    glDrawBuffers(draw_buffers.size(), draw_buffers.data());
  }

  void CreateProgram() {
    program = LinkProgram();
    model_view_location = glGetUniformLocation(program, "model_view");
    projection_location = glGetUniformLocation(program, "projection");
    label_location = glGetUniformLocation(program, "label");
    ambient_location = glGetUniformLocation(program, "ambient");
    num_lights_location = glGetUniformLocation(program, "num_lights");
    towards_light_location = glGetUniformLocation(program, "towards_light");
    light_rgb_location = glGetUniformLocation(program, "light_rgb");
  }

  void Release() {
    if (context == nullptr) return;
    if (OSMesaMakeCurrent(context, default_buffer.data(), GL_UNSIGNED_BYTE, 1,
                          1)) {
      for (const GpuMesh& mesh : meshes) {
        glDeleteVertexArrays(1, &mesh.vertex_array);
        glDeleteBuffers(1, &mesh.vertex_buffer);
        glDeleteBuffers(1, &mesh.index_buffer);
      }
      if (fbo != 0) glDeleteFramebuffers(1, &fbo);
      glDeleteRenderbuffers(renderbuffers.size(), renderbuffers.data());
      if (program != 0) glDeleteProgram(program);
      OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    }
    std::lock_guard<std::mutex> lock(ContextMutex());
    OSMesaDestroyContext(context);
    context = nullptr;
  }

  RenderOutput Draw(const Camera& camera,
                    const std::vector<RenderObject>& objects,
                    const RenderWindow& window, const ShadingOptions& shading);
};

RenderOutput Renderer::Impl::Draw(const Camera& camera,
                                  const std::vector<RenderObject>& objects,
                                  const RenderWindow& window,
                                  const ShadingOptions& shading) {
  const int width = window.output_width;
  const int height = window.output_height;
  if (width <= 0 || height <= 0 || !(window.width > 0.0) ||
      !(window.height > 0.0) || !std::isfinite(window.x0) ||
      !std::isfinite(window.y0)) {
    std::ostringstream message;
    message << "Renderer: empty or invalid window (x0 " << window.x0 << ", y0 "
            << window.y0 << ", " << window.width << "x" << window.height
            << " rendered at " << width << "x" << height << ")";
    throw Error(message.str());
  }
  if (width > max_width || height > max_height) {
    std::ostringstream message;
    message << "Renderer: output " << width << "x" << height
            << " exceeds the renderer's " << max_width << "x" << max_height;
    throw Error(message.str());
  }
  for (const RenderObject& object : objects) {
    if (object.mesh_id < 0 ||
        object.mesh_id >= static_cast<int>(meshes.size())) {
      std::ostringstream message;
      message << "Renderer: unknown mesh id " << object.mesh_id << " ("
              << meshes.size() << " meshes added)";
      throw Error(message.str());
    }
  }
  if (static_cast<int>(shading.lights.size()) > ShadingOptions::kMaxLights) {
    throw Error("Renderer: " + std::to_string(shading.lights.size()) +
                " lights, at most " +
                std::to_string(ShadingOptions::kMaxLights));
  }
  std::array<GLfloat, 3 * ShadingOptions::kMaxLights> towards_light{};
  std::array<GLfloat, 3 * ShadingOptions::kMaxLights> light_rgb{};
  for (size_t k = 0; k < shading.lights.size(); ++k) {
    const Eigen::Vector3d& direction = shading.lights[k].direction_camera;
    // Eigen normalises a zero vector to zero: test the norm itself.
    if (!(direction.norm() > 0.0) || !direction.allFinite() ||
        !shading.lights[k].rgb.allFinite()) {
      throw Error("Renderer: light " + std::to_string(k) +
                  " has a zero or non-finite direction or strength");
    }
    const Eigen::Vector3d l = direction.normalized();
    for (int i = 0; i < 3; ++i) {
      towards_light[3 * k + i] = static_cast<GLfloat>(l[i]);
      light_rgb[3 * k + i] = static_cast<GLfloat>(shading.lights[k].rgb[i]);
    }
  }
  if (!shading.ambient_rgb.allFinite()) {
    throw Error("Renderer: the ambient term is not finite");
  }

  MakeCurrent();
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glViewport(0, 0, width, height);
  glScissor(0, 0, width, height);
  glEnable(GL_SCISSOR_TEST);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  const std::array<GLfloat, 4> zero_float = {0, 0, 0, 0};
  const std::array<GLuint, 4> zero_uint = {0, 0, 0, 0};
  const GLfloat far_depth = 1.0f;
  glClearBufferfv(GL_COLOR, 0, zero_float.data());
  glClearBufferfv(GL_COLOR, 1, zero_float.data());
  glClearBufferuiv(GL_COLOR, 2, zero_uint.data());
  glClearBufferfv(GL_COLOR, 3, zero_float.data());
  glClearBufferfv(GL_DEPTH, 0, &far_depth);

  glUseProgram(program);
  const std::array<float, 16> projection = ProjectionMatrix(camera, window);
  glUniformMatrix4fv(projection_location, 1, GL_FALSE, projection.data());
  glUniform3f(ambient_location, shading.ambient_rgb.x(),
              shading.ambient_rgb.y(), shading.ambient_rgb.z());
  glUniform1i(num_lights_location, static_cast<GLint>(shading.lights.size()));
  glUniform3fv(towards_light_location, ShadingOptions::kMaxLights,
               towards_light.data());
  glUniform3fv(light_rgb_location, ShadingOptions::kMaxLights,
               light_rgb.data());
  for (const RenderObject& object : objects) {
    const GpuMesh& mesh = meshes[object.mesh_id];
    const std::array<float, 16> model_view = ModelViewMatrix(object.pose);
    glUniformMatrix4fv(model_view_location, 1, GL_FALSE, model_view.data());
    glUniform1ui(label_location, object.label);
    glBindVertexArray(mesh.vertex_array);
    glDrawElements(GL_TRIANGLES, mesh.num_indices, GL_UNSIGNED_INT, nullptr);
  }
  glBindVertexArray(0);
  CheckGlError("drawing");

  // Float targets are never clamped on read-back (GL_CLAMP_READ_COLOR's
  // default clamps fixed-point buffers only); set it explicitly anyway, since
  // clamping would silently erase negative object coordinates.
  glClampColor(GL_CLAMP_READ_COLOR, GL_FALSE);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  RenderOutput output;
  output.object_coordinates_mm.create(height, width, CV_32FC3);
  output.depth_mm.create(height, width, CV_32FC1);
  output.label.create(height, width, CV_16UC1);
  output.color.create(height, width, CV_8UC3);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, width, height, GL_RGB, GL_FLOAT,
               output.object_coordinates_mm.data);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, 0, width, height, GL_RED, GL_FLOAT, output.depth_mm.data);
  glReadBuffer(GL_COLOR_ATTACHMENT2);
  glReadPixels(0, 0, width, height, GL_RED_INTEGER, GL_UNSIGNED_SHORT,
               output.label.data);
  glReadBuffer(GL_COLOR_ATTACHMENT3);
  glReadPixels(0, 0, width, height, GL_BGR, GL_UNSIGNED_BYTE,
               output.color.data);
  CheckGlError("reading back");
  return output;
}

Renderer::Renderer(int max_width, int max_height) : impl_(new Impl) {
  if (max_width <= 0 || max_height <= 0) {
    std::ostringstream message;
    message << "Renderer: invalid maximum size " << max_width << "x"
            << max_height;
    throw Error(message.str());
  }
  impl_->max_width = max_width;
  impl_->max_height = max_height;
  impl_->CreateContext();
  try {
    impl_->MakeCurrent();
    impl_->CreateFramebuffer();
    impl_->CreateProgram();
    CheckGlError("setting up");
  } catch (...) {
    impl_->Release();
    throw;
  }
}

Renderer::~Renderer() { impl_->Release(); }

int Renderer::AddMesh(const Mesh& mesh) {
  ValidateMesh(mesh);
  const std::vector<Eigen::Vector3f> computed_normals =
      mesh.normals.empty() ? AreaWeightedNormals(mesh)
                           : std::vector<Eigen::Vector3f>();
  const std::vector<Eigen::Vector3f>& normals =
      mesh.normals.empty() ? computed_normals : mesh.normals;
  // Triangles reordered for vertex-cache locality and vertices renumbered in
  // order of first use (meshoptimizer): the same surface, but llvmpipe's
  // vertex stage then shades each vertex about once. Scan and decimated
  // orders measured up to several times slower.
  std::vector<unsigned int> scan_order;
  scan_order.reserve(3 * mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      scan_order.push_back(static_cast<unsigned int>(t[k]));
    }
  }
  const size_t num_vertices = mesh.vertices_mm.size();
  std::vector<unsigned int> indices(scan_order.size());
  meshopt_optimizeVertexCache(indices.data(), scan_order.data(),
                              scan_order.size(), num_vertices);
  std::vector<unsigned int> remap(num_vertices);
  const size_t num_used = meshopt_optimizeVertexFetchRemap(
      remap.data(), indices.data(), indices.size(), num_vertices);
  meshopt_remapIndexBuffer(indices.data(), indices.data(), indices.size(),
                           remap.data());
  // Interleaved position, normal, colour.
  constexpr int kFloatsPerVertex = 9;
  std::vector<float> vertex_data(kFloatsPerVertex * num_used);
  for (size_t i = 0; i < num_vertices; ++i) {
    if (remap[i] == ~0u) continue;  // in no triangle
    const Eigen::Vector3f color = mesh.colors.empty()
                                      ? Eigen::Vector3f::Constant(kDefaultGrey)
                                      : mesh.colors[i];
    float* out = vertex_data.data() + kFloatsPerVertex * remap[i];
    for (const Eigen::Vector3f* v :
         {&mesh.vertices_mm[i], &normals[i], &color}) {
      out = std::copy(v->data(), v->data() + 3, out);
    }
  }

  impl_->MakeCurrent();
  Impl::GpuMesh gpu;
  glGenVertexArrays(1, &gpu.vertex_array);
  glBindVertexArray(gpu.vertex_array);
  glGenBuffers(1, &gpu.vertex_buffer);
  glBindBuffer(GL_ARRAY_BUFFER, gpu.vertex_buffer);
  glBufferData(GL_ARRAY_BUFFER, vertex_data.size() * sizeof(float),
               vertex_data.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &gpu.index_buffer);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.index_buffer);
  static_assert(sizeof(GLuint) == sizeof(unsigned int));
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(GLuint),
               indices.data(), GL_STATIC_DRAW);
  const GLsizei stride = kFloatsPerVertex * sizeof(float);
  for (GLuint attribute = 0; attribute < 3; ++attribute) {
    glEnableVertexAttribArray(attribute);
    glVertexAttribPointer(
        attribute, 3, GL_FLOAT, GL_FALSE, stride,
        reinterpret_cast<const void*>(3 * attribute * sizeof(float)));
  }
  glBindVertexArray(0);
  gpu.num_indices = static_cast<GLsizei>(indices.size());
  impl_->meshes.push_back(gpu);
  CheckGlError("uploading a mesh");
  return static_cast<int>(impl_->meshes.size()) - 1;
}

RenderOutput Renderer::Render(const Camera& camera,
                              const std::vector<RenderObject>& objects,
                              const ShadingOptions& shading) {
  RenderWindow window;
  window.width = camera.width();
  window.height = camera.height();
  window.output_width = camera.width();
  window.output_height = camera.height();
  return impl_->Draw(camera, objects, window, shading);
}

RenderOutput Renderer::RenderCrop(const Camera& camera,
                                  const std::vector<RenderObject>& objects,
                                  const RenderWindow& window,
                                  const ShadingOptions& shading) {
  return impl_->Draw(camera, objects, window, shading);
}

}  // namespace posesynth
