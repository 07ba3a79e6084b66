#include "posesynth/cnn/cnn_architecture.h"

#include <sstream>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

int64_t ConvParameters(int64_t in, int64_t out) { return (9 * in + 1) * out; }
int64_t DenseParameters(int64_t in, int64_t out) { return (in + 1) * out; }

}  // namespace

const char* GlobalPoolName(GlobalPool pool) {
  return pool == GlobalPool::kMean ? "mean" : "max";
}

GlobalPool ParseGlobalPool(const std::string& name) {
  if (name == "max") return GlobalPool::kMax;
  if (name == "mean") return GlobalPool::kMean;
  throw Error("global pool '" + name +
              "' is neither 'max' (the paper's) nor 'mean'");
}

void CnnArchitecture::Validate() const {
  const int widths[] = {input_channels, conv1, conv2, conv3, conv4, fc1, fc2};
  for (int width : widths) {
    if (width <= 0 || width > kMaxWidth) {
      throw Error("CnnArchitecture: every width must be positive and at most " +
                  std::to_string(kMaxWidth) + " (" + ToString() + ")");
    }
  }
  if (input_size_px < 14) {
    throw Error("CnnArchitecture: input_size_px " +
                std::to_string(input_size_px) +
                " is below 14, the least that four valid 3x3 convolutions "
                "and a 2x2 pooling leave a pixel of");
  }
}

int64_t CnnArchitecture::NumParameters() const {
  return ConvParameters(input_channels, conv1) + ConvParameters(conv1, conv2) +
         ConvParameters(conv2, conv3) + ConvParameters(conv3, conv4) +
         DenseParameters(conv4, fc1) + DenseParameters(fc1, fc2) +
         DenseParameters(fc2, 1);
}

double CnnArchitecture::ForwardFlop() const {
  const double n1 = input_size_px - 2, n2 = input_size_px - 4;
  const double n3 = (input_size_px - 4) / 2 - 2, n4 = n3 - 2;
  const double multiply_adds =
      n1 * n1 * 9.0 * input_channels * conv1 + n2 * n2 * 9.0 * conv1 * conv2 +
      n3 * n3 * 9.0 * conv2 * conv3 + n4 * n4 * 9.0 * conv3 * conv4 +
      1.0 * conv4 * fc1 + 1.0 * fc1 * fc2 + fc2;
  return 2.0 * multiply_adds;
}

std::string CnnArchitecture::ToString() const {
  std::ostringstream out;
  out << "input " << input_channels << "x" << input_size_px << "x"
      << input_size_px << ", conv " << conv1 << "-" << conv2 << "-pool-"
      << conv3 << "-" << conv4 << "-" << GlobalPoolName(global_pool)
      << "pool, fc " << fc1 << "-" << fc2 << "-1";
  return out.str();
}

bool CnnArchitecture::operator==(const CnnArchitecture& other) const {
  return input_channels == other.input_channels &&
         input_size_px == other.input_size_px && conv1 == other.conv1 &&
         conv2 == other.conv2 && conv3 == other.conv3 && conv4 == other.conv4 &&
         fc1 == other.fc1 && fc2 == other.fc2 &&
         global_pool == other.global_pool;
}

}  // namespace posesynth
