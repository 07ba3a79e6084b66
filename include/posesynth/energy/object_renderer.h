#pragma once

#include <map>
#include <memory>
#include <tuple>

#include "posesynth/core/camera.h"
#include "posesynth/core/pose.h"
#include "posesynth/io/object_model.h"
#include "posesynth/render/renderer.h"
#include "posesynth/render/window_rasterizer.h"

namespace posesynth {

// Renders one object model at a pose in a window of the image (the
// synthesis step of analysis-by-synthesis): depth, object coordinates and
// label, no colour. Meshes are decimated to at most max_triangles once per
// model, keyed by obj_id and mesh size. The renders are WindowRasterizer's,
// which draws what Renderer (OSMesa) draws (render/window_rasterizer.h) at a
// fraction of llvmpipe's cost per window (docs/performance.md). One
// instance per thread.
class ObjectRenderer {
 public:
  ObjectRenderer(int max_window_px, int max_triangles);
  ~ObjectRenderer();
  ObjectRenderer(const ObjectRenderer&) = delete;
  ObjectRenderer& operator=(const ObjectRenderer&) = delete;

  // The model at `pose` in `window` (output at most max_window_px a side;
  // throws posesynth::Error when larger). Label 1 marks the object.
  RenderOutput Render(const Camera& camera, const ObjectModel& model,
                      const Pose& pose, const RenderWindow& window);

  int max_window_px() const { return max_window_px_; }

 private:
  WindowRasterizer& RasterizerOf(const ObjectModel& model);

  int max_window_px_;
  int max_triangles_;
  std::map<std::tuple<int, size_t, size_t>, std::unique_ptr<WindowRasterizer>>
      rasterizers_;
};

}  // namespace posesynth
