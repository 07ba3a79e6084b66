#include "posesynth/io/mesh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <fstream>

#include "io_testing.h"
#include "posesynth/core/error.h"

namespace posesynth {
namespace {

const std::string kModels = POSESYNTH_SOURCE_DIR "/data/lmo/models";
const std::string kModelsEval = POSESYNTH_SOURCE_DIR "/data/lmo/models_eval";

// A unit square in z = 0 (two triangles, normals +z) and one more vertex on
// no face, with the colours red, green, blue, white and 50% grey.
const float kPositions[5][3] = {
    {0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}, {5, 5, 5}};
const unsigned char kColors[5][4] = {{255, 0, 0, 255},
                                     {0, 255, 0, 255},
                                     {0, 0, 255, 255},
                                     {255, 255, 255, 255},
                                     {51, 102, 204, 128}};

std::string PlyHeader(const std::string& format, bool with_normals_colors) {
  std::string header = "ply\nformat " + format +
                       " 1.0\nelement vertex 5\n"
                       "property float x\nproperty float y\nproperty float z\n";
  if (with_normals_colors) {
    header +=
        "property float nx\nproperty float ny\nproperty float nz\n"
        "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        "property uchar alpha\n";
  }
  return header +
         "element face 2\nproperty list uchar int vertex_indices\n"
         "end_header\n";
}

void ExpectSquare(const Mesh& mesh, bool normals_from_file) {
  ASSERT_EQ(mesh.vertices_mm.size(), 5u);
  ASSERT_EQ(mesh.num_triangles(), 2);
  for (int v = 0; v < 5; ++v) {
    EXPECT_EQ(
        mesh.vertices_mm[v],
        Eigen::Vector3f(kPositions[v][0], kPositions[v][1], kPositions[v][2]))
        << v;
  }
  EXPECT_EQ(mesh.triangles[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(mesh.triangles[1], Eigen::Vector3i(0, 2, 3));
  ASSERT_EQ(mesh.normals.size(), 5u);
  for (int v = 0; v < 4; ++v) {
    EXPECT_LT((mesh.normals[v] - Eigen::Vector3f(0, 0, 1)).norm(), 1e-6) << v;
  }
  // The file's normal, or none for a vertex on no triangle.
  EXPECT_LT((mesh.normals[4] - (normals_from_file ? Eigen::Vector3f(1, 0, 0)
                                                  : Eigen::Vector3f::Zero()))
                .norm(),
            1e-6);
}

TEST(MeshTest, AsciiPlyWithNormalsAndColours) {
  const io_testing::TempDir dir("mesh_ascii");
  std::string ply = PlyHeader("ascii", true);
  for (int v = 0; v < 5; ++v) {
    ply += std::to_string(kPositions[v][0]) + " " +
           std::to_string(kPositions[v][1]) + " " +
           std::to_string(kPositions[v][2]) + (v < 4 ? " 0 0 1 " : " 1 0 0 ");
    for (int c = 0; c < 4; ++c) ply += std::to_string(kColors[v][c]) + " ";
    ply += "\n";
  }
  ply += "3 0 1 2\n3 0 2 3\n";
  io_testing::WriteFile(dir.path() + "/square.ply", ply);
  const Mesh mesh = ReadMesh(dir.path() + "/square.ply");
  ExpectSquare(mesh, true);
  ASSERT_EQ(mesh.colors.size(), 5u);
  EXPECT_EQ(mesh.colors[0], Eigen::Vector3f(1, 0, 0));
  EXPECT_EQ(mesh.colors[1], Eigen::Vector3f(0, 1, 0));
  EXPECT_EQ(mesh.colors[2], Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(mesh.colors[3], Eigen::Vector3f(1, 1, 1));
  EXPECT_LT((mesh.colors[4] - Eigen::Vector3f(0.2f, 0.4f, 0.8f)).norm(), 1e-6);
}

TEST(MeshTest, BinaryPlyWithNormalsAndColoursAndQuads) {
  const io_testing::TempDir dir("mesh_binary");
  std::string ply = PlyHeader("binary_little_endian", true);
  for (int v = 0; v < 5; ++v) {
    const float normal[3] = {v < 4 ? 0.0f : 1.0f, 0.0f, v < 4 ? 1.0f : 0.0f};
    ply.append(reinterpret_cast<const char*>(kPositions[v]), 12);
    ply.append(reinterpret_cast<const char*>(normal), 12);
    ply.append(reinterpret_cast<const char*>(kColors[v]), 4);
  }
  // One triangle and one quad (triangulated: the square's second half and a
  // third triangle).
  const int triangle[3] = {0, 1, 2};
  ply += static_cast<char>(3);
  ply.append(reinterpret_cast<const char*>(triangle), 12);
  const int quad[4] = {0, 2, 3, 4};
  ply += static_cast<char>(4);
  ply.append(reinterpret_cast<const char*>(quad), 16);
  io_testing::WriteFile(dir.path() + "/square.ply", ply);
  const Mesh mesh = ReadMesh(dir.path() + "/square.ply");
  ASSERT_EQ(mesh.vertices_mm.size(), 5u);
  ASSERT_EQ(mesh.num_triangles(), 3);
  EXPECT_EQ(mesh.vertices_mm[4], Eigen::Vector3f(5, 5, 5));
  EXPECT_EQ(mesh.normals[4], Eigen::Vector3f(1, 0, 0));
  EXPECT_LT((mesh.colors[4] - Eigen::Vector3f(0.2f, 0.4f, 0.8f)).norm(), 1e-6);
  EXPECT_EQ(mesh.triangles[0], Eigen::Vector3i(0, 1, 2));
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(t[k], 0);
      EXPECT_LT(t[k], 5);
    }
  }
}

TEST(MeshTest, PlyWithoutNormalsGetsAreaWeightedNormals) {
  const io_testing::TempDir dir("mesh_no_normals");
  std::string ply = PlyHeader("ascii", false);
  for (int v = 0; v < 5; ++v) {
    ply += std::to_string(kPositions[v][0]) + " " +
           std::to_string(kPositions[v][1]) + " " +
           std::to_string(kPositions[v][2]) + "\n";
  }
  ply += "3 0 1 2\n3 0 2 3\n";
  io_testing::WriteFile(dir.path() + "/square.ply", ply);
  const Mesh mesh = ReadMesh(dir.path() + "/square.ply");
  ExpectSquare(mesh, false);
  EXPECT_TRUE(mesh.colors.empty());
}

TEST(MeshTest, ObjVerticesAreTheFilesReferencedVertices) {
  const io_testing::TempDir dir("mesh_obj");
  // A square of two triangles and a quad on its edge 0-1 (5 vertices); assimp
  // makes one vertex per face corner (10), the reader joins them again.
  io_testing::WriteFile(dir.path() + "/shape.obj",
                        "v 0 0 0\nv 10 0 0\nv 10 10 0\nv 0 10 0\nv 10 0 10\n"
                        "v 0 0 10\nf 1 2 3\nf 1 3 4\nf 1 2 5 6\n");
  const Mesh mesh = ReadMesh(dir.path() + "/shape.obj");
  ASSERT_EQ(mesh.vertices_mm.size(), 6u);
  EXPECT_EQ(mesh.num_triangles(), 4);
  ASSERT_EQ(mesh.normals.size(), 6u);
  // Vertex 2 lies on the z = 0 square only; vertex 4 on the y = 0 quad only.
  for (size_t v = 0; v < mesh.vertices_mm.size(); ++v) {
    if (mesh.vertices_mm[v] == Eigen::Vector3f(10, 10, 0)) {
      EXPECT_LT((mesh.normals[v] - Eigen::Vector3f(0, 0, 1)).norm(), 1e-6);
    }
    if (mesh.vertices_mm[v] == Eigen::Vector3f(10, 0, 10)) {
      EXPECT_LT((mesh.normals[v] - Eigen::Vector3f(0, -1, 0)).norm(), 1e-6);
    }
  }
  float sum_z = 0.0f;
  for (const Eigen::Vector3f& v : mesh.vertices_mm) sum_z += v.z();
  EXPECT_EQ(sum_z, 20.0f);  // each file vertex once
}

TEST(MeshTest, BundledLmoModelKeepsTheFilesVertices) {
  const Mesh mesh = ReadMesh(kModels + "/obj_000001.ply");
  // The PLY header: element vertex 5841, element face 11678.
  ASSERT_EQ(mesh.vertices_mm.size(), 5841u);
  ASSERT_EQ(mesh.num_triangles(), 11678);
  ASSERT_EQ(mesh.normals.size(), 5841u);
  ASSERT_EQ(mesh.colors.size(), 5841u);
  // First vertex line: -23.0565 17.4191 -6.756 -0.617876 0.77406 -0.138061
  // 148 57 57 255; last: -13.2041 8.3638 39.6843 -0.717124 0.407571 0.565348
  // 157 74 73 255.
  EXPECT_EQ(mesh.vertices_mm[0], Eigen::Vector3f(-23.0565f, 17.4191f, -6.756f));
  EXPECT_EQ(mesh.normals[0], Eigen::Vector3f(-0.617876f, 0.77406f, -0.138061f));
  EXPECT_LT((mesh.colors[0] - Eigen::Vector3f(148, 57, 57) / 255.0f).norm(),
            1e-6);
  EXPECT_EQ(mesh.vertices_mm[5840],
            Eigen::Vector3f(-13.2041f, 8.3638f, 39.6843f));
  EXPECT_LT((mesh.colors[5840] - Eigen::Vector3f(157, 74, 73) / 255.0f).norm(),
            1e-6);
  // First and last face lines: 3 3639 3638 4246, 3 1667 1665 570.
  EXPECT_EQ(mesh.triangles[0], Eigen::Vector3i(3639, 3638, 4246));
  EXPECT_EQ(mesh.triangles[11677], Eigen::Vector3i(1667, 1665, 570));
}

TEST(MeshTest, ModelsEvalPlyHasComputedOutwardNormals) {
  const Mesh mesh = ReadMesh(kModelsEval + "/obj_000001.ply");
  // Binary PLY without normals or colours: 2825 vertices, 5646 faces.
  ASSERT_EQ(mesh.vertices_mm.size(), 2825u);
  ASSERT_EQ(mesh.num_triangles(), 5646);
  EXPECT_TRUE(mesh.colors.empty());
  ASSERT_EQ(mesh.normals.size(), 2825u);
  // The full model's file normals point outward (away from the centroid for
  // most vertices); the computed ones must as well.
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  for (const Eigen::Vector3f& v : mesh.vertices_mm) centroid += v;
  centroid /= static_cast<float>(mesh.vertices_mm.size());
  int outward = 0;
  for (size_t v = 0; v < mesh.vertices_mm.size(); ++v) {
    EXPECT_NEAR(mesh.normals[v].norm(), 1.0f, 1e-5);
    if (mesh.normals[v].dot(mesh.vertices_mm[v] - centroid) > 0) ++outward;
  }
  EXPECT_GT(outward, 0.8 * mesh.vertices_mm.size());
}

TEST(MeshTest, DecimateKeepsAttributesOfKeptVertices) {
  const Mesh mesh = ReadMesh(kModels + "/obj_000001.ply");
  const Mesh small = Decimate(mesh, 2000);
  EXPECT_LE(small.num_triangles(), 2000);
  EXPECT_GT(small.num_triangles(), 1000);
  ASSERT_EQ(small.normals.size(), small.vertices_mm.size());
  ASSERT_EQ(small.colors.size(), small.vertices_mm.size());
  // Compact: every vertex is used.
  std::vector<bool> used(small.vertices_mm.size(), false);
  for (const Eigen::Vector3i& t : small.triangles) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(t[k], 0);
      ASSERT_LT(t[k], static_cast<int>(used.size()));
      used[t[k]] = true;
    }
  }
  EXPECT_EQ(std::count(used.begin(), used.end(), false), 0);
  // Kept vertices are original ones, in their original order, with their
  // attributes.
  size_t original = 0;
  for (size_t v = 0; v < small.vertices_mm.size(); ++v) {
    while (original < mesh.vertices_mm.size() &&
           mesh.vertices_mm[original] != small.vertices_mm[v]) {
      ++original;
    }
    ASSERT_LT(original, mesh.vertices_mm.size()) << v;
    EXPECT_EQ(small.normals[v], mesh.normals[original]);
    EXPECT_EQ(small.colors[v], mesh.colors[original]);
    ++original;
  }
  // The shape is kept: the bounding box shrinks by little.
  Eigen::AlignedBox3f box_full, box_small;
  for (const auto& v : mesh.vertices_mm) box_full.extend(v);
  for (const auto& v : small.vertices_mm) box_small.extend(v);
  EXPECT_LT((box_full.sizes() - box_small.sizes()).cwiseAbs().maxCoeff(), 5.0f);

  const Mesh same = Decimate(mesh, mesh.num_triangles());
  EXPECT_EQ(same.vertices_mm.size(), mesh.vertices_mm.size());
  EXPECT_EQ(same.triangles, mesh.triangles);
  EXPECT_THROW(Decimate(mesh, 0), Error);
}

TEST(MeshTest, DecimateReachesTheBoundOnNonManifoldMeshes) {
  // 50 triangles sharing one edge: edge collapses cannot remove any, the
  // vertex-clustering fallback must still meet the bound.
  Mesh book;
  book.vertices_mm = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0, 0, 10)};
  for (int i = 0; i < 50; ++i) {
    const float angle = 2.0f * static_cast<float>(M_PI) * i / 50.0f;
    book.vertices_mm.emplace_back(10 * std::cos(angle), 10 * std::sin(angle),
                                  5);
    book.triangles.emplace_back(0, 1, 2 + i);
  }
  const Mesh small = Decimate(book, 3);
  EXPECT_LE(small.num_triangles(), 3);
  for (const Eigen::Vector3i& t : small.triangles) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT(t[k], static_cast<int>(small.vertices_mm.size()));
    }
  }
  EXPECT_LE(small.vertices_mm.size(), 3u * small.triangles.size());
}

TEST(MeshTest, BadFilesNameTheFile) {
  const io_testing::TempDir dir("mesh_bad");
  const std::string missing = dir.path() + "/missing.ply";
  io_testing::ExpectErrorContains([&] { ReadMesh(missing); },
                                  {missing, "missing"});
  const std::string garbage = dir.path() + "/garbage.ply";
  io_testing::WriteFile(garbage, "ply\nformat ascii 1.0\nelement vertex x\n");
  io_testing::ExpectErrorContains(
      [&] { ReadMesh(garbage); },
      {garbage, "element 'vertex' has count 'x', expected a non-negative"});
  const std::string no_end = dir.path() + "/no_end.ply";
  io_testing::WriteFile(no_end,
                        "ply\nformat ascii 1.0\nelement vertex 3\n"
                        "property float x\n");
  io_testing::ExpectErrorContains([&] { ReadMesh(no_end); },
                                  {no_end, "no end_header"});
  const std::string bad_index = dir.path() + "/bad_index.ply";
  io_testing::WriteFile(bad_index,
                        "ply\nformat ascii 1.0\nelement vertex 3\nproperty "
                        "float x\nproperty float y\nproperty float z\n"
                        "element face 1\nproperty list uchar int "
                        "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                        "3 0 1 7\n");
  io_testing::ExpectErrorContains([&] { ReadMesh(bad_index); },
                                  {bad_index, "unreadable", "out of range"});
  const std::string not_mesh = dir.path() + "/not_mesh.obj";
  io_testing::WriteFile(not_mesh, "\x01\x02 no mesh at all\n");
  io_testing::ExpectErrorContains([&] { ReadMesh(not_mesh); }, {not_mesh});
  const std::string points = dir.path() + "/points.ply";
  io_testing::WriteFile(points,
                        "ply\nformat ascii 1.0\nelement vertex 3\nproperty "
                        "float x\nproperty float y\nproperty float z\n"
                        "end_header\n0 0 0\n1 0 0\n0 1 0\n");
  io_testing::ExpectErrorContains([&] { ReadMesh(points); },
                                  {points, "no faces"});
  const std::string truncated = dir.path() + "/truncated.ply";
  std::ifstream source(kModelsEval + "/obj_000001.ply", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(source)),
                          std::istreambuf_iterator<char>());
  io_testing::WriteFile(truncated, bytes.substr(0, bytes.size() / 3));
  io_testing::ExpectErrorContains([&] { ReadMesh(truncated); }, {truncated});
}

// A binary PLY whose face list once made assimp's triangulation abort the
// process (found by fuzz/mesh_fuzzer.cc): it now reads, or fails with an
// error, like any other file.
TEST(MeshTest, AMalformedFaceListDoesNotAbort) {
  const std::string path = std::string(POSESYNTH_SOURCE_DIR) +
                           "/fuzz/regressions/mesh/malformed_face_list.ply";
  try {
    const Mesh mesh = ReadMesh(path);
    for (const Eigen::Vector3i& t : mesh.triangles) {
      EXPECT_TRUE(
          (t.array() >= 0).all() &&
          (t.array() < static_cast<int>(mesh.vertices_mm.size())).all());
    }
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos);
  }
}

}  // namespace
}  // namespace posesynth
