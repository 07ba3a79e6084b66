// ImportModels: a folder of plain meshes becomes BOP models numbered in
// sorted file order with computed models_info; a BOP folder keeps its
// diameters and symmetries; a large mesh is decimated for rendering and
// kept whole for evaluation; a wrong unit is warned about by file.

#include "posesynth/bundle/model_import.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "posesynth/core/error.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/mesh.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

class ModelImportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() /
            ("model_import_test_" + std::to_string(getpid())))
               .string();
    fs::remove_all(dir_);
    fs::create_directories(dir_ + "/meshes");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A tetrahedron of edge `size` in the file's unit.
  void Tetrahedron(const std::string& name, double size) {
    std::ofstream(dir_ + "/meshes/" + name)
        << "v 0 0 0\nv " << size << " 0 0\nv 0 " << size << " 0\nv 0 0 " << size
        << "\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n";
  }

  std::string dir_;
};

TEST_F(ModelImportTest, PlainMeshesAreNumberedInSortedOrder) {
  Tetrahedron("b_box.obj", 100);
  Tetrahedron("a_cup.obj", 50);
  std::ofstream(dir_ + "/meshes/notes.txt") << "not a mesh";
  ModelImportOptions options;
  options.models_dir = dir_ + "/meshes";
  const std::vector<ImportedObject> objects =
      ImportModels(options, dir_ + "/bundle");
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].object.obj_id, 1);
  EXPECT_EQ(objects[0].object.name, "a_cup");
  EXPECT_EQ(objects[1].object.name, "b_box");
  EXPECT_NEAR(objects[0].object.diameter_mm, 50 * std::sqrt(2.0), 1e-4);
  EXPECT_EQ(objects[0].color_source, "none");
  EXPECT_TRUE(objects[0].warning.empty());
  const BopDataset dataset(dir_ + "/bundle");
  const ObjectModel model = dataset.LoadModel(2);
  EXPECT_NEAR(model.info.diameter_mm, 100 * std::sqrt(2.0), 1e-4);
  EXPECT_EQ(model.mesh.num_triangles(), 4);
  EXPECT_NEAR(model.info.size_mm.x(), 100.0, 1e-6);
}

TEST_F(ModelImportTest, MetresTakenForMillimetresAreWarnedAbout) {
  Tetrahedron("small.obj", 0.1);  // 10 cm in metres
  ModelImportOptions options;
  options.models_dir = dir_ + "/meshes";
  std::vector<ImportedObject> objects = ImportModels(options, dir_ + "/a");
  EXPECT_NE(objects[0].warning.find("small.obj"), std::string::npos);
  EXPECT_NE(objects[0].warning.find("--mesh_unit"), std::string::npos);
  options.unit = MeshUnit::kMetre;
  objects = ImportModels(options, dir_ + "/b");
  EXPECT_TRUE(objects[0].warning.empty()) << objects[0].warning;
  EXPECT_NEAR(objects[0].object.diameter_mm, 100 * std::sqrt(2.0), 1e-3);
}

TEST_F(ModelImportTest, BopFolderKeepsSymmetriesAndLargeMeshesAreDecimated) {
  // The LM-O eggbox (10) is symmetric; its mesh has more triangles than the
  // render limit set here.
  ModelImportOptions options;
  options.models_dir = POSESYNTH_SOURCE_DIR "/data/lmo/models";
  options.obj_ids = {10};
  options.max_render_triangles = 5000;
  const std::vector<ImportedObject> objects =
      ImportModels(options, dir_ + "/bundle");
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_TRUE(objects[0].symmetric);
  EXPECT_EQ(objects[0].object.name, "obj_000010");
  EXPECT_LE(objects[0].render_triangles, 5000);
  EXPECT_GT(objects[0].triangles, 5000);
  const BopDataset dataset(dir_ + "/bundle");
  const BopDataset source(POSESYNTH_SOURCE_DIR "/data/lmo");
  EXPECT_TRUE(dataset.LoadModel(10).info.IsSymmetric());
  EXPECT_DOUBLE_EQ(dataset.LoadModel(10).info.diameter_mm,
                   source.LoadModel(10).info.diameter_mm);
  EXPECT_LE(dataset.LoadModel(10).mesh.num_triangles(), 5000);
  EXPECT_EQ(dataset.LoadEvalModel(10).mesh.num_triangles(),
            objects[0].triangles);
}

TEST_F(ModelImportTest, BadFoldersAreNamed) {
  ModelImportOptions options;
  options.models_dir = dir_ + "/meshes";
  try {
    ImportModels(options, dir_ + "/bundle");
    FAIL() << "a folder without meshes was accepted";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("holds no mesh file"),
              std::string::npos);
  }
  Tetrahedron("one.obj", 10);
  options.obj_ids = {2};
  EXPECT_THROW(ImportModels(options, dir_ + "/bundle"), Error);
  options.models_dir = dir_ + "/absent";
  EXPECT_THROW(ImportModels(options, dir_ + "/bundle"), Error);
}

}  // namespace
}  // namespace posesynth
