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

// The parameters of one architecture under the header of another (conv1
// of 3 where the weights were made with 4) are refused with both counts.
TEST(WeightsFileTest, RefusesTheParametersOfAnotherArchitecture) {
  CnnArchitecture made;
  made.input_size_px = 16;
  made.conv1 = 4;
  made.conv2 = made.conv3 = made.conv4 = made.fc1 = made.fc2 = 3;
  WeightsBlock block;
  block.header.architecture = made;
  block.parameters.assign(made.NumParameters(), 0.5f);
  std::stringstream written;
  WriteWeights(written, block);
  std::string bytes = written.str();
  const int32_t conv1 = 3;  // after magic, version, channels and input size
  bytes.replace(8 + 4 + 4 + 4, sizeof(conv1),
                reinterpret_cast<const char*>(&conv1), sizeof(conv1));
  CnnArchitecture header = made;
  header.conv1 = 3;
  std::stringstream file(bytes);
  try {
    ReadWeights(file, "other.pscnn");
    ADD_FAILURE() << "the weights of another architecture were read";
  } catch (const Error& error) {
    ::testing::Test::RecordProperty("error_message_1", error.what());
    EXPECT_EQ(std::string(error.what()),
              "other.pscnn: " + std::to_string(made.NumParameters()) +
                  " parameters stored, the architecture (" + header.ToString() +
                  ") has " + std::to_string(header.NumParameters()));
  }
}

}  // namespace
}  // namespace posesynth
