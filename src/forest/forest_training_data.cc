#include "posesynth/forest/forest_training_data.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <memory>

#include "posesynth/core/error.h"
#include "posesynth/core/progress_bar.h"
#include "posesynth/io/image_io.h"
#include "posesynth/render/renderer.h"

namespace posesynth {
namespace {

// Pixels drawn from one instance or one image's background.
struct Drawn {
  std::vector<TrainingPixel> structure;  // TrainingSet::pixels
  std::vector<TrainingPixel> leaf_only;  // TrainingSet::leaf_pixels
};

// Draws k = min(n, max(structure_count, leaf_count)) of the n candidates
// without replacement (partial Fisher-Yates), in the order drawn: the first
// min(n, structure_count) for the tree structure, from structure_rng, the
// rest for the leaves only, from leaf_rng, so that the structure's draw does
// not depend on leaf_count. Each drawn pixel stands for n / k of the
// candidates (its weight), since the leaves count all k.
Drawn Draw(std::vector<TrainingPixel> candidates, int structure_count,
           int leaf_count, Rng* structure_rng, Rng* leaf_rng) {
  const int n = static_cast<int>(candidates.size());
  const int structure = std::min(n, structure_count);
  const int k = std::min(n, std::max(structure_count, leaf_count));
  for (int i = 0; i < k; ++i) {
    Rng* rng = i < structure ? structure_rng : leaf_rng;
    std::swap(candidates[i], candidates[rng->UniformInt(i, n - 1)]);
  }
  candidates.resize(k);
  for (TrainingPixel& pixel : candidates) {
    pixel.weight = static_cast<float>(n) / static_cast<float>(k);
  }
  Drawn drawn;
  drawn.leaf_only.assign(candidates.begin() + structure, candidates.end());
  candidates.resize(structure);
  drawn.structure = std::move(candidates);
  return drawn;
}

struct LabelledImage {
  FeatureImage image;
  Drawn pixels;  // image index still 0
};

void Append(Drawn drawn, Drawn* to) {
  to->structure.insert(to->structure.end(), drawn.structure.begin(),
                       drawn.structure.end());
  to->leaf_only.insert(to->leaf_only.end(), drawn.leaf_only.begin(),
                       drawn.leaf_only.end());
}

}  // namespace

std::vector<ForestObject> ForestObjectsOf(const BopDataset& dataset,
                                          const std::vector<int>& obj_ids) {
  const ModelsInfo& info = dataset.models_info();
  std::vector<int> ids = obj_ids;
  if (ids.empty()) {
    for (const auto& [obj_id, model_info] : info) ids.push_back(obj_id);
  }
  std::vector<ForestObject> objects;
  for (int obj_id : ids) {
    const auto it = info.find(obj_id);
    if (it == info.end()) {
      throw Error(dataset.root() + "/models/models_info.json: no object " +
                  std::to_string(obj_id));
    }
    ForestObject object;
    object.obj_id = obj_id;
    object.box_min_mm = it->second.min_mm.cast<float>();
    object.box_size_mm = it->second.size_mm.cast<float>();
    if ((object.box_size_mm.array() <= 0.0f).any()) {
      throw Error(dataset.root() + "/models/models_info.json: object " +
                  std::to_string(obj_id) + " has an empty box");
    }
    objects.push_back(object);
  }
  return objects;
}

std::vector<std::pair<int, int>> SplitImages(const BopDataset& dataset,
                                             const std::string& split,
                                             int max_images) {
  std::vector<std::pair<int, int>> all;
  for (int scene_id : dataset.SceneIds(split)) {
    for (int im_id : dataset.ImageIds(split, scene_id)) {
      all.emplace_back(scene_id, im_id);
    }
  }
  if (max_images <= 0 || max_images >= static_cast<int>(all.size())) {
    return all;
  }
  std::vector<std::pair<int, int>> chosen;
  for (int i = 0; i < max_images; ++i) {
    chosen.push_back(all[static_cast<size_t>(i) * all.size() / max_images]);
  }
  return chosen;
}

TrainingSet BuildTrainingSet(const BopDataset& dataset,
                             const TrainingDataOptions& options,
                             const Rng& rng) {
  TrainingSet set;
  set.objects = ForestObjectsOf(dataset, options.obj_ids);
  std::map<int, int> object_index;
  for (size_t k = 0; k < set.objects.size(); ++k) {
    object_index[set.objects[k].obj_id] = static_cast<int>(k);
  }
  const std::vector<std::pair<int, int>> frames =
      SplitImages(dataset, options.split, options.max_images);
  if (frames.empty()) {
    throw Error(dataset.root() + "/" + options.split + ": no images");
  }
  // Meshes of every object annotated anywhere (targets and others, which
  // occlude the targets), loaded once.
  std::map<int, Mesh> meshes;
  for (const auto& [obj_id, model_info] : dataset.models_info()) {
    Mesh mesh = dataset.LoadModel(obj_id).mesh;
    meshes[obj_id] = options.max_render_triangles > 0
                         ? Decimate(mesh, options.max_render_triangles)
                         : std::move(mesh);
  }

  std::vector<LabelledImage> labelled(frames.size());
  std::unique_ptr<ProgressBar> progress;
  if (options.show_progress) {
    progress = std::make_unique<ProgressBar>(
        static_cast<int64_t>(frames.size()),
        "labelling " + options.split + " pixels", "img");
  }
  const int threads =
      options.num_threads > 0 ? options.num_threads : omp_get_max_threads();
  std::string error_message;
#pragma omp parallel num_threads(threads)
  {
    std::unique_ptr<Renderer> renderer;
    std::map<int, int> mesh_ids;
#pragma omp for schedule(dynamic)
    for (int f = 0; f < static_cast<int>(frames.size()); ++f) {
      try {
        const auto [scene_id, im_id] = frames[f];
        const Frame frame = dataset.LoadFrame(options.split, scene_id, im_id);
        if (frame.rgb.empty() || frame.depth_mm.empty()) {
          throw Error(dataset.ScenePath(options.split, scene_id) + ": image " +
                      std::to_string(im_id) + " lacks rgb or depth");
        }
        const int width = frame.rgb.cols, height = frame.rgb.rows;
        if (!renderer) {
          renderer = std::make_unique<Renderer>(width, height);
          for (const auto& [obj_id, mesh] : meshes) {
            mesh_ids[obj_id] = renderer->AddMesh(mesh);
          }
        }
        std::vector<RenderObject> objects;
        for (size_t i = 0; i < frame.gt.size(); ++i) {
          const auto it = mesh_ids.find(frame.gt[i].obj_id);
          if (it == mesh_ids.end()) {
            throw Error(dataset.ScenePath(options.split, scene_id) +
                        "/scene_gt.json: image " + std::to_string(im_id) +
                        " annotates unknown object " +
                        std::to_string(frame.gt[i].obj_id));
          }
          RenderObject object;
          object.mesh_id = it->second;
          object.pose = frame.gt[i].pose;
          object.label = static_cast<uint16_t>(i + 1);
          objects.push_back(object);
        }
        const RenderOutput render = renderer->Render(frame.camera, objects);
        LabelledImage& out = labelled[f];
        out.image =
            FeatureImage(frame.rgb, frame.depth_mm, options.probe_smoothing);
        cv::Mat any_visible = cv::Mat::zeros(height, width, CV_8UC1);
        Rng image_rng = rng.Fork(static_cast<uint64_t>(f));
        Rng leaf_rng = image_rng.Fork(1);
        for (size_t i = 0; i < frame.gt.size(); ++i) {
          const cv::Mat mask =
              dataset.LoadMaskVisib(options.split, scene_id, im_id,
                                    static_cast<int>(i), frame.rgb.size());
          any_visible |= mask;
          const auto index = object_index.find(frame.gt[i].obj_id);
          if (index == object_index.end()) continue;
          std::vector<TrainingPixel> candidates;
          for (int y = 0; y < height; ++y) {
            const uint8_t* m = mask.ptr<uint8_t>(y);
            const uint16_t* label = render.label.ptr<uint16_t>(y);
            const cv::Vec3f* xyz =
                render.object_coordinates_mm.ptr<cv::Vec3f>(y);
            for (int x = 0; x < width; ++x) {
              if (m[x] == 0 || label[x] != i + 1 || !out.image.HasDepth(x, y)) {
                continue;
              }
              TrainingPixel pixel;
              pixel.x = static_cast<int16_t>(x);
              pixel.y = static_cast<int16_t>(y);
              pixel.object = static_cast<int16_t>(index->second);
              for (int a = 0; a < 3; ++a) pixel.coordinates_mm[a] = xyz[x][a];
              candidates.push_back(pixel);
            }
          }
          Append(
              Draw(std::move(candidates), options.object_pixels_per_image,
                   options.leaf_object_pixels_per_image, &image_rng, &leaf_rng),
              &out.pixels);
        }
        std::vector<TrainingPixel> background;
        for (int y = 0; y < height; ++y) {
          const uint8_t* visible = any_visible.ptr<uint8_t>(y);
          for (int x = 0; x < width; ++x) {
            if (visible[x] != 0 || !out.image.HasDepth(x, y)) {
              continue;
            }
            TrainingPixel pixel;
            pixel.x = static_cast<int16_t>(x);
            pixel.y = static_cast<int16_t>(y);
            background.push_back(pixel);
          }
        }
        Append(Draw(std::move(background), options.background_pixels_per_image,
                    options.leaf_background_pixels_per_image, &image_rng,
                    &leaf_rng),
               &out.pixels);
      } catch (const std::exception& error) {
        // An exception must not leave the OpenMP region (std::terminate):
        // the first is rethrown after it as posesynth::Error.
#pragma omp critical(forest_training_data_error)
        if (error_message.empty()) error_message = error.what();
      }
      if (progress) progress->Advance();
    }
  }
  progress.reset();
  if (!error_message.empty()) throw Error(error_message);

  for (size_t f = 0; f < labelled.size(); ++f) {
    set.images.push_back(labelled[f].image);
    for (TrainingPixel pixel : labelled[f].pixels.structure) {
      pixel.image = static_cast<int32_t>(f);
      set.pixels.push_back(pixel);
    }
    for (TrainingPixel pixel : labelled[f].pixels.leaf_only) {
      pixel.image = static_cast<int32_t>(f);
      set.leaf_pixels.push_back(pixel);
    }
  }
  if (set.pixels.empty()) {
    throw Error(dataset.root() + "/" + options.split +
                ": no training pixel with depth");
  }
  return set;
}

}  // namespace posesynth
