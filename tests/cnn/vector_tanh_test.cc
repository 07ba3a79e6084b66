#include "posesynth/cnn/vector_tanh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace posesynth {
namespace {

// Each kernel the CPU has; TanhInPlace(values, count) runs the first.
class VectorTanhTest : public testing::TestWithParam<VectorIsa> {
 protected:
  void SetUp() override {
    if (!VectorIsaSupported(GetParam())) {
      GTEST_SKIP() << "this CPU lacks the instruction set";
    }
  }
  void Tanh(std::vector<float>& values, int64_t count) {
    TanhInPlace(values.data(), count, GetParam());
  }
};

// The error of TanhInPlace against tanh in double precision, relative to
// the result, over every 1/4096 of [-12, 12] and a geometric sweep of small
// arguments down to the smallest normal float.
TEST_P(VectorTanhTest, AgreesWithTanhToAFewUlp) {
  std::vector<float> x;
  for (int i = -12 * 4096; i <= 12 * 4096; ++i) x.push_back(i / 4096.0f);
  for (float v = 1.0f; v > std::numeric_limits<float>::min(); v *= 0.7f) {
    x.push_back(v);
    x.push_back(-v);
  }
  // Around the switch between the series and the exponential.
  for (float v = 0.54f; v < 0.56f; v = std::nextafter(v, 1.0f)) x.push_back(v);
  std::vector<float> y = x;
  Tanh(y, static_cast<int64_t>(y.size()));
  double worst = 0.0;
  float worst_x = 0.0f;
  for (size_t i = 0; i < x.size(); ++i) {
    const double truth = std::tanh(static_cast<double>(x[i]));
    const double error = truth == 0.0
                             ? std::abs(y[i])
                             : std::abs(y[i] - truth) / std::abs(truth);
    if (error > worst) {
      worst = error;
      worst_x = x[i];
    }
  }
  // 2.5e-7 is 2 ulp at the bottom of a binade; the worst measured is 1.8e-7,
  // just above the switch to the exponential (tanh 0.502).
  EXPECT_LT(worst, 2.5e-7) << "at x = " << worst_x;
}

TEST_P(VectorTanhTest, SaturatesExactlyAndKeepsSignsAndNaN) {
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> x = {
      0.0f,   -0.0f, 10.0f,
      -10.0f, 50.0f, -1e30f,
      inf,    -inf,  std::numeric_limits<float>::quiet_NaN()};
  Tanh(x, static_cast<int64_t>(x.size()));
  EXPECT_EQ(x[0], 0.0f);
  EXPECT_FALSE(std::signbit(x[0]));
  EXPECT_EQ(x[1], 0.0f);
  EXPECT_TRUE(std::signbit(x[1]));
  EXPECT_EQ(x[2], 1.0f);
  EXPECT_EQ(x[3], -1.0f);
  EXPECT_EQ(x[4], 1.0f);
  EXPECT_EQ(x[5], -1.0f);
  EXPECT_EQ(x[6], 1.0f);
  EXPECT_EQ(x[7], -1.0f);
  EXPECT_TRUE(std::isnan(x[8]));
}

// Every element of a buffer longer than one thread's share and of no round
// length is computed once, and only those asked for: the float after the
// range keeps its value.
TEST_P(VectorTanhTest, EveryElementOfALongBufferOnce) {
  const int64_t count = (int64_t{1} << 18) + 13;
  std::vector<float> values(count + 1);
  for (int64_t i = 0; i < count + 1; ++i) {
    values[i] = static_cast<float>((i % 2001) - 1000) / 250.0f;
  }
  const std::vector<float> x = values;
  Tanh(values, count);
  for (int64_t i = 0; i < count; ++i) {
    ASSERT_NEAR(values[i], std::tanh(static_cast<double>(x[i])),
                4e-7 * std::abs(std::tanh(static_cast<double>(x[i]))))
        << i;
  }
  EXPECT_EQ(values[count], x[count]);
  Tanh(values, 0);  // nothing to do
}

INSTANTIATE_TEST_SUITE_P(Kernels, VectorTanhTest,
                         testing::Values(VectorIsa::kAvx512, VectorIsa::kAvx2,
                                         VectorIsa::kSse2),
                         [](const testing::TestParamInfo<VectorIsa>& info) {
                           switch (info.param) {
                             case VectorIsa::kAvx512:
                               return "avx512";
                             case VectorIsa::kAvx2:
                               return "avx2";
                             default:
                               return "sse2";
                           }
                         });

// The dispatching entry point gives what the best kernel gives.
TEST(VectorTanhDispatchTest, RunsTheBestKernelOfThisCpu) {
  std::vector<float> x;
  for (int i = -4000; i <= 4000; ++i) x.push_back(i / 500.0f);
  std::vector<float> best = x;
  for (VectorIsa isa :
       {VectorIsa::kAvx512, VectorIsa::kAvx2, VectorIsa::kSse2}) {
    if (VectorIsaSupported(isa)) {
      TanhInPlace(best.data(), static_cast<int64_t>(best.size()), isa);
      break;
    }
  }
  TanhInPlace(x.data(), static_cast<int64_t>(x.size()));
  EXPECT_EQ(x, best);
}

}  // namespace
}  // namespace posesynth
