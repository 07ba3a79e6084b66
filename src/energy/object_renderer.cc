#include "posesynth/energy/object_renderer.h"

#include <string>

#include "posesynth/core/error.h"

namespace posesynth {

ObjectRenderer::ObjectRenderer(int max_window_px, int max_triangles)
    : max_window_px_(max_window_px), max_triangles_(max_triangles) {
  if (max_window_px < 1 || max_triangles < 1) {
    throw Error("ObjectRenderer: max_window_px and max_triangles must be >= 1");
  }
}

ObjectRenderer::~ObjectRenderer() = default;

int ObjectRenderer::MeshId(const ObjectModel& model) {
  const auto key = std::make_tuple(model.obj_id, model.mesh.vertices_mm.size(),
                                   model.mesh.triangles.size());
  const auto found = mesh_ids_.find(key);
  if (found != mesh_ids_.end()) return found->second;
  if (!renderer_) {
    renderer_ = std::make_unique<Renderer>(max_window_px_, max_window_px_);
  }
  const int id = renderer_->AddMesh(Decimate(model.mesh, max_triangles_));
  mesh_ids_.emplace(key, id);
  return id;
}

RenderOutput ObjectRenderer::Render(const Camera& camera,
                                    const ObjectModel& model, const Pose& pose,
                                    const RenderWindow& window) {
  if (window.output_width > max_window_px_ ||
      window.output_height > max_window_px_) {
    throw Error("ObjectRenderer: window of " +
                std::to_string(window.output_width) + "x" +
                std::to_string(window.output_height) + " px exceeds " +
                std::to_string(max_window_px_) + " px");
  }
  RenderObject object;
  object.mesh_id = MeshId(model);
  object.pose = pose;
  object.label = 1;
  return renderer_->RenderCrop(camera, {object}, window);
}

}  // namespace posesynth
