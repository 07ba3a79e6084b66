#include "posesynth/energy/cnn_energy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "posesynth/core/error.h"
#include "posesynth/energy/window.h"

namespace posesynth {
namespace {

// The networks, once each is known to take the energy's six channels and
// all the same input.
std::vector<std::shared_ptr<EnergyNetwork>> Checked(
    std::vector<std::shared_ptr<EnergyNetwork>> networks) {
  if (networks.empty()) throw Error("CnnEnergy: no network");
  for (const std::shared_ptr<EnergyNetwork>& network : networks) {
    if (!network) throw Error("CnnEnergy: no network");
    if (network->architecture().input_channels != CnnEnergy::kNumChannels) {
      throw Error("CnnEnergy: the network takes " +
                  std::to_string(network->architecture().input_channels) +
                  " channels, the energy makes 6");
    }
  }
  if (!CnnEnergy::SameInput(networks)) {
    std::string inputs;
    for (const std::shared_ptr<EnergyNetwork>& network : networks) {
      inputs += (inputs.empty() ? "" : "; ") +
                std::to_string(network->architecture().input_size_px) +
                " px, " + network->header().input_encoding.ToString();
    }
    throw Error("CnnEnergy: the networks take different inputs (" + inputs +
                ")");
  }
  return networks;
}

double MeanBrachmannWeight(
    const std::vector<std::shared_ptr<EnergyNetwork>>& networks) {
  double sum = 0.0;
  for (const auto& network : networks) {
    sum += network->header().brachmann_weight;
  }
  return sum / static_cast<double>(networks.size());
}

bool HasDepth(float depth_mm) {
  return depth_mm > 0 && std::isfinite(depth_mm);
}

}  // namespace

CnnEnergy::CnnEnergy(std::shared_ptr<EnergyNetwork> network,
                     const CnnEnergyConfig& config)
    : CnnEnergy(std::vector<std::shared_ptr<EnergyNetwork>>{std::move(network)},
                config) {}

CnnEnergy::CnnEnergy(std::vector<std::shared_ptr<EnergyNetwork>> networks,
                     const CnnEnergyConfig& config)
    : networks_(Checked(std::move(networks))),
      config_(config),
      size_px_(networks_.front()->architecture().input_size_px),
      supersampling_(networks_.front()->header().input_encoding.supersampling),
      renderer_(size_px_ * supersampling_, config.max_triangles) {}

bool CnnEnergy::SameInput(
    const std::vector<std::shared_ptr<EnergyNetwork>>& networks) {
  const EnergyNetwork& first = *networks.front();
  for (const std::shared_ptr<EnergyNetwork>& network : networks) {
    if (network->architecture().input_size_px !=
            first.architecture().input_size_px ||
        !(network->header().input_encoding == first.header().input_encoding)) {
      return false;
    }
  }
  return true;
}

RenderWindow CnnEnergy::Window(const Observation& observation,
                               const Pose& pose) const {
  const int samples_px = size_px_ * supersampling_;
  RenderWindow window =
      ObjectWindow(*observation.camera, pose,
                   observation.model->info.diameter_mm, samples_px);
  if (window.output_width > 0) {
    window.output_width = samples_px;
    window.output_height = samples_px;
  }
  return window;
}

void CnnEnergy::FillInput(const Observation& observation, const Pose& pose,
                          float* image) {
  const int s = size_px_;
  const int k = supersampling_;
  const size_t plane = static_cast<size_t>(s) * s;
  std::fill(image, image + kNumChannels * plane, 0.0f);
  float* observed_depth = image;
  float* rendered_depth = image + plane;
  float* rendered_mask = image + 2 * plane;
  float* depth_mask = image + 3 * plane;
  float* probability = image + 4 * plane;
  float* coordinates = image + 5 * plane;

  const Camera& camera = *observation.camera;
  const cv::Mat& depth = *observation.depth_mm;
  const ObjectPrediction& prediction = *observation.prediction;
  const double t_z = pose.translation_mm().z();
  const double diameter_mm = observation.model->info.diameter_mm;
  const CnnInputEncoding& encoding = networks_.front()->header().input_encoding;
  // A depth relative to t_z as the network takes it (CnnInputEncoding).
  auto depth_channel = [&](double relative_mm) {
    if (encoding.depth_in_millimetres()) return static_cast<float>(relative_mm);
    const double clip = encoding.depth_clip_diameters;
    return static_cast<float>(
        std::clamp(relative_mm / diameter_mm, -clip, clip));
  };

  const RenderWindow window = Window(observation, pose);
  RenderOutput render;
  if (window.output_width > 0) {
    render = renderer_.Render(camera, *observation.model, pose, window);
    ++cost_.renders;
  }
  // Sample (row, col) of the k s x k s grid adds 1/k^2 of its channels to
  // input pixel (row / k, col / k); with k = 1 each is the pixel itself.
  const float share = 1.0f / static_cast<float>(k * k);
  for (int row = 0; row < k * s; ++row) {
    for (int col = 0; col < k * s; ++col) {
      const size_t i = static_cast<size_t>(row / k) * s + col / k;
      bool rendered = false;
      float z_h = 0.0f;
      cv::Vec3f y_h;
      if (!render.label.empty() && render.label.at<uint16_t>(row, col) != 0) {
        rendered = true;
        z_h = render.depth_mm.at<float>(row, col);
        y_h = render.object_coordinates_mm.at<cv::Vec3f>(row, col);
      }
      bool inside = false;
      cv::Point q;
      if (window.output_width > 0) {
        q = WindowSamplePixel(window, col, row);
        inside = q.x >= 0 && q.y >= 0 && q.x < camera.width() &&
                 q.y < camera.height();
      }
      const float d = inside ? depth.at<float>(q) : 0.0f;
      observed_depth[i] +=
          share * (HasDepth(d) ? depth_channel(d - t_z) : 0.0f);
      depth_mask[i] += share * (HasDepth(d) ? 1.0f : -1.0f);
      rendered_depth[i] += share * (rendered ? depth_channel(z_h - t_z) : 0.0f);
      rendered_mask[i] += share * (rendered ? 1.0f : -1.0f);
      probability[i] +=
          share *
          (inside ? 2.0f * prediction.probability.at<float>(q) - 1.0f : -1.0f);
      if (!rendered) continue;  // no coordinate channel: 0
      // The distance to the combined prediction; 1 (a diameter) where no
      // tree holds a coordinate.
      float distance = 1.0f;
      if (inside) {
        const cv::Vec3f y = prediction.CombinedCoordinateMm(q.x, q.y);
        if (std::isfinite(y[0])) {
          distance = static_cast<float>(cv::norm(y - y_h) / diameter_mm);
        }
      }
      coordinates[i] += share * distance;
    }
  }
}

CnnInput CnnEnergy::MakeInput(const Observation& observation,
                              const std::vector<Pose>& poses) {
  if (!observation.camera || !observation.depth_mm || !observation.prediction ||
      !observation.model) {
    throw Error("CnnEnergy: incomplete observation");
  }
  const cv::Size size(observation.camera->width(),
                      observation.camera->height());
  const ObjectPrediction& prediction = *observation.prediction;
  bool consistent = observation.depth_mm->size() == size &&
                    observation.depth_mm->type() == CV_32FC1 &&
                    prediction.probability.size() == size &&
                    prediction.probability.type() == CV_32FC1;
  for (const cv::Mat& coordinates : prediction.tree_coordinates_mm) {
    consistent = consistent && coordinates.size() == size &&
                 coordinates.type() == CV_32FC3;
  }
  for (const cv::Mat& probability : prediction.tree_probability) {
    consistent = consistent && probability.size() == size &&
                 probability.type() == CV_32FC1;
  }
  if (!consistent) {
    throw Error("CnnEnergy: depth or prediction of object " +
                std::to_string(prediction.obj_id) +
                " does not match the camera's image size or types");
  }
  if (!(observation.model->info.diameter_mm > 0.0)) {
    throw Error("CnnEnergy: model of object " +
                std::to_string(observation.model->obj_id) +
                " has no positive diameter");
  }
  CnnInput input(static_cast<int>(poses.size()), kNumChannels, size_px_);
  for (size_t k = 0; k < poses.size(); ++k) {
    FillInput(observation, poses[k], input.Image(static_cast<int>(k)));
  }
  return input;
}

double CnnEnergy::Evaluate(const Observation& observation, const Pose& pose) {
  return EvaluateBatch(observation, {pose})[0];
}

std::vector<double> CnnEnergy::EvaluateBatch(const Observation& observation,
                                             const std::vector<Pose>& poses) {
  if (poses.empty()) return {};
  cost_.evaluations += static_cast<int64_t>(poses.size());
  std::vector<double> energies = NetworkEnergies(MakeInput(observation, poses));
  // alpha E_B: zeros, without rendering, for the paper's energy.
  const std::vector<double> fixed = BrachmannTerm(observation, poses);
  for (size_t k = 0; k < poses.size(); ++k) energies[k] += fixed[k];
  return energies;
}

std::vector<double> CnnEnergy::NetworkEnergies(const CnnInput& input) const {
  std::vector<double> energies(input.batch, 0.0);
  for (const std::shared_ptr<EnergyNetwork>& network : networks_) {
    const std::vector<double> f = network->Forward(input);
    for (size_t k = 0; k < energies.size(); ++k) energies[k] += f[k];
  }
  const double n = static_cast<double>(networks_.size());
  for (double& energy : energies) energy /= n;
  return energies;
}

std::vector<double> CnnEnergy::BrachmannTerm(const Observation& observation,
                                             const std::vector<Pose>& poses) {
  const double alpha = MeanBrachmannWeight(networks_);
  std::vector<double> terms(poses.size(), 0.0);
  if (alpha == 0.0) return terms;
  if (!brachmann_) {
    brachmann_ = std::make_unique<BrachmannEnergy>(config_.brachmann);
  }
  const int64_t renders = brachmann_->cost().renders;
  for (size_t k = 0; k < poses.size(); ++k) {
    terms[k] = alpha * brachmann_->Evaluate(observation, poses[k]);
  }
  cost_.renders += brachmann_->cost().renders - renders;
  return terms;
}

}  // namespace posesynth
