// ImportMesh: a user's mesh files as BOP models. A grey OBJ keeps no
// colours; an OBJ with an MTL and a texture image is coloured from the
// image at each vertex (after subdivision); metres are scaled to mm; each
// bad file is refused with its name.

#include "posesynth/io/mesh_import.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "posesynth/core/error.h"
#include "posesynth/io/model_info_from_mesh.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

class MeshImportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mesh_import_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  // A 100 x 50 mm quad in z = 0 (two triangles), texture coordinates
  // spanning the image, with the material line `material`.
  std::string Quad(const std::string& name, const std::string& material) {
    return Write(name, material +
                           "v 0 0 0\nv 100 0 0\nv 100 50 0\nv 0 50 0\n"
                           "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n" +
                           (material.empty() ? "" : "usemtl m\n") +
                           "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n");
  }

  fs::path dir_;
};

TEST_F(MeshImportTest, GreyMeshKeepsNoColours) {
  const ImportedMesh imported =
      ImportMesh(Quad("grey.obj", ""), MeshUnit::kMillimetre);
  EXPECT_EQ(imported.color_source, "none");
  EXPECT_TRUE(imported.mesh.colors.empty());
  EXPECT_EQ(imported.mesh.num_triangles(), 2);
  ASSERT_EQ(imported.mesh.normals.size(), imported.mesh.vertices_mm.size());
  for (const Eigen::Vector3f& n : imported.mesh.normals) {
    EXPECT_NEAR(std::abs(n.z()), 1.0f, 1e-5f);
  }
  EXPECT_NEAR(MeshDiameterMm(imported.mesh), std::hypot(100.0, 50.0), 1e-4);
}

TEST_F(MeshImportTest, PlyAndStlWithoutColoursKeepNone) {
  // assimp gives these an unnamed white and a default material of its own.
  const std::string ply =
      Write("grey.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
            "property float y\nproperty float z\nelement face 1\n"
            "property list uchar int vertex_indices\nend_header\n"
            "0 0 0\n10 0 0\n0 10 0\n3 0 1 2\n");
  const std::string stl =
      Write("grey.stl",
            "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
            "vertex 10 0 0\nvertex 0 10 0\nendloop\nendfacet\nendsolid t\n");
  for (const std::string& path : {ply, stl}) {
    const ImportedMesh imported = ImportMesh(path, MeshUnit::kMillimetre);
    EXPECT_EQ(imported.color_source, "none") << path;
    EXPECT_TRUE(imported.mesh.colors.empty()) << path;
  }
}

TEST_F(MeshImportTest, MetresBecomeMillimetres) {
  const std::string path =
      Write("metre.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.05 0\nf 1 2 3\n");
  const ImportedMesh imported = ImportMesh(path, MeshUnit::kMetre);
  EXPECT_NEAR(MeshDiameterMm(imported.mesh), std::hypot(100.0, 50.0), 1e-3);
}

TEST_F(MeshImportTest, TextureIsSampledAtTheVertices) {
  // Left half of the image red, right half blue: after subdivision, the
  // vertices left of x = 45 mm are red and right of x = 55 mm blue.
  cv::Mat texture(64, 64, CV_8UC3, cv::Scalar(0, 0, 255));  // BGR red
  texture.colRange(32, 64).setTo(cv::Scalar(255, 0, 0));    // blue
  ASSERT_TRUE(cv::imwrite((dir_ / "texture.png").string(), texture));
  Write("quad.mtl", "newmtl m\nKd 1 1 1\nmap_Kd texture.png\n");
  const ImportedMesh imported = ImportMesh(
      Quad("textured.obj", "mtllib quad.mtl\n"), MeshUnit::kMillimetre);
  EXPECT_EQ(imported.color_source.rfind("texture ", 0), 0u)
      << imported.color_source;
  EXPECT_GT(imported.subdivisions, 0);
  ASSERT_EQ(imported.mesh.colors.size(), imported.mesh.vertices_mm.size());
  int left = 0, right = 0;
  for (size_t v = 0; v < imported.mesh.vertices_mm.size(); ++v) {
    const float x = imported.mesh.vertices_mm[v].x();
    const Eigen::Vector3f& c = imported.mesh.colors[v];
    if (x < 45.0f && x > 1.0f) {
      EXPECT_GT(c.x(), 0.9f);
      EXPECT_LT(c.z(), 0.1f);
      ++left;
    } else if (x > 55.0f && x < 99.0f) {
      EXPECT_LT(c.x(), 0.1f);
      EXPECT_GT(c.z(), 0.9f);
      ++right;
    }
  }
  EXPECT_GT(left, 10);
  EXPECT_GT(right, 10);
}

TEST_F(MeshImportTest, MissingTextureIsNamed) {
  Write("bad.mtl", "newmtl m\nmap_Kd nowhere.png\n");
  try {
    ImportMesh(Quad("bad_texture.obj", "mtllib bad.mtl\n"),
               MeshUnit::kMillimetre);
    FAIL() << "a missing texture image was accepted";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("nowhere.png"), std::string::npos)
        << error.what();
  }
}

TEST_F(MeshImportTest, BadMeshesAreRefusedWithTheirName) {
  const struct {
    std::string name, text, problem;
  } cases[] = {
      {"points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces"},
      {"one_point.obj", "v 5 5 5\nv 5 5 5\nv 5 5 5\nf 1 2 3\n", "one point"},
      {"garbage.ply", "ply\nformat nonsense\n", "unreadable"},
  };
  for (const auto& c : cases) {
    const std::string path = Write(c.name, c.text);
    try {
      ImportMesh(path, MeshUnit::kMillimetre);
      ADD_FAILURE() << c.name << " was accepted";
    } catch (const Error& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(path), std::string::npos) << message;
      EXPECT_NE(message.find(c.problem), std::string::npos) << message;
    }
  }
  EXPECT_THROW(ImportMesh((dir_ / "absent.obj").string(), MeshUnit::kMetre),
               Error);
}

TEST(UnitWarningTest, WarnsOutsideFiveMillimetresToFiveMetres) {
  EXPECT_EQ(UnitWarning("a.ply", 5.0), "");
  EXPECT_EQ(UnitWarning("a.ply", 5000.0), "");
  EXPECT_NE(UnitWarning("a.ply", 0.2).find("--mesh_unit"), std::string::npos);
  EXPECT_NE(UnitWarning("a.ply", 0.2).find("a.ply"), std::string::npos);
  EXPECT_NE(UnitWarning("a.ply", 150000.0).find("above 5 m"),
            std::string::npos);
}

TEST(ParseMeshUnitTest, TakesMmAndM) {
  EXPECT_EQ(ParseMeshUnit("mesh_unit", "mm"), MeshUnit::kMillimetre);
  EXPECT_EQ(ParseMeshUnit("mesh_unit", "m"), MeshUnit::kMetre);
  EXPECT_THROW(ParseMeshUnit("mesh_unit", "cm"), Error);
}

}  // namespace
}  // namespace posesynth
