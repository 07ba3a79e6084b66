// WritePly writes what ReadMesh reads back: the same vertices in the same
// order, normals, colours to 1/255, faces.

#include "posesynth/io/ply_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

TEST(PlyWriterTest, RoundTripsThroughReadMesh) {
  Mesh mesh;
  mesh.vertices_mm = {{0, 0, 0}, {10, 0, 0}, {0, 20, 0}, {0, 0, 30}};
  mesh.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  mesh.normals = VertexNormals(mesh);
  mesh.colors = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.5f, 0.5f, 0.5f}};
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("ply_writer_" + std::to_string(getpid()) + ".ply"))
                               .string();
  WritePly(path, mesh);
  const Mesh read = ReadMesh(path);
  std::filesystem::remove(path);
  ASSERT_EQ(read.vertices_mm.size(), mesh.vertices_mm.size());
  ASSERT_EQ(read.triangles.size(), mesh.triangles.size());
  ASSERT_EQ(read.colors.size(), mesh.colors.size());
  for (size_t v = 0; v < mesh.vertices_mm.size(); ++v) {
    EXPECT_TRUE(read.vertices_mm[v].isApprox(mesh.vertices_mm[v]));
    EXPECT_TRUE(read.normals[v].isApprox(mesh.normals[v], 1e-5f));
    EXPECT_LT((read.colors[v] - mesh.colors[v]).cwiseAbs().maxCoeff(),
              0.5f / 255.0f + 1e-6f);
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    EXPECT_EQ(read.triangles[t], mesh.triangles[t]);
  }
}

TEST(PlyWriterTest, RefusesMismatchedAttributes) {
  Mesh mesh;
  mesh.vertices_mm = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  mesh.colors = {{1, 0, 0}};
  EXPECT_THROW(WritePly("/tmp/never_written.ply", mesh), Error);
  EXPECT_FALSE(std::filesystem::exists("/tmp/never_written.ply"));
}

}  // namespace
}  // namespace posesynth
