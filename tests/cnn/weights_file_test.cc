#include "posesynth/cnn/weights_file.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

template <typename T>
void Put(std::ostream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

// A header of an accepted architecture of 3.9e10 parameters with none of
// them after it is refused as truncated, after reading what is there (it
// used to allocate the 154 GB first).
TEST(WeightsFileTest, RefusesMoreParametersThanTheFileHolds) {
  CnnArchitecture a;
  a.conv1 = a.conv2 = CnnArchitecture::kMaxWidth;
  std::stringstream file;
  file.write("PSCNNWTS", 8);
  Put(file, uint32_t{3});
  for (int32_t v : {a.input_channels, a.input_size_px, a.conv1, a.conv2,
                    a.conv3, a.conv4, a.fc1, a.fc2}) {
    Put(file, v);
  }
  Put(file, 0.0);          // depth_clip_diameters
  Put(file, 0.0);          // brachmann_weight
  Put(file, uint64_t{1});  // seed
  Put(file, uint32_t{0});  // training config length
  Put(file, static_cast<uint64_t>(a.NumParameters()));
  try {
    ReadWeights(file, "forged.pscnn");
    ADD_FAILURE() << "forged weights were read";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("forged.pscnn: truncated"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace posesynth
