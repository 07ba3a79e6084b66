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

WindowRasterizer& ObjectRenderer::RasterizerOf(const ObjectModel& model) {
  const auto key = std::make_tuple(model.obj_id, model.mesh.vertices_mm.size(),
                                   model.mesh.triangles.size());
  std::unique_ptr<WindowRasterizer>& rasterizer = rasterizers_[key];
  if (!rasterizer) {
    rasterizer = std::make_unique<WindowRasterizer>(
        Decimate(model.mesh, max_triangles_));
  }
  return *rasterizer;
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
  return RasterizerOf(model).Render(camera, pose, window);
}

}  // namespace posesynth
