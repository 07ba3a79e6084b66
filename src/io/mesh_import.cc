#include "posesynth/io/mesh_import.h"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <utility>

#include "posesynth/core/error.h"
#include "posesynth/io/model_info_from_mesh.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxTexturedTriangles = 400000;
constexpr double kTargetEdgeOfDiagonal = 0.01;

// A merged mesh before colouring: positions, and per vertex the texture
// coordinate and the index of its part's texture (-1: none).
struct RawMesh {
  Mesh mesh;
  std::vector<Eigen::Vector2f> uv;
  std::vector<int> texture;
  std::vector<Eigen::Vector3f> color;  // vertex or material colour
};

// The diffuse texture of a material: a file beside the mesh, or one
// embedded in it ("*0"). Empty when the material has none.
cv::Mat LoadDiffuseTexture(const aiScene& scene, const aiMaterial& material,
                           const std::string& mesh_path, std::string* name) {
  aiString texture_path;
  if (material.GetTexture(aiTextureType_DIFFUSE, 0, &texture_path) !=
      AI_SUCCESS) {
    return cv::Mat();
  }
  const std::string text = texture_path.C_Str();
  if (const aiTexture* embedded = scene.GetEmbeddedTexture(text.c_str())) {
    *name = mesh_path + " (embedded texture " + text + ")";
    if (embedded->mHeight == 0) {  // compressed: PNG, JPEG, ...
      const cv::Mat bytes(1, static_cast<int>(embedded->mWidth), CV_8UC1,
                          const_cast<aiTexel*>(embedded->pcData));  // read only
      cv::Mat image = cv::imdecode(bytes, cv::IMREAD_COLOR);
      if (image.empty()) throw Error(*name + ": cannot decode the texture");
      return image;
    }
    cv::Mat bgra(static_cast<int>(embedded->mHeight),
                 static_cast<int>(embedded->mWidth), CV_8UC4,
                 const_cast<aiTexel*>(embedded->pcData));  // aiTexel is BGRA
    cv::Mat image;
    cv::cvtColor(bgra, image, cv::COLOR_BGRA2BGR);
    return image;
  }
  std::string relative = text;
  std::replace(relative.begin(), relative.end(), '\\', '/');
  const fs::path file = fs::path(mesh_path).parent_path() / relative;
  *name = file.string();
  cv::Mat image = cv::imread(file.string(), cv::IMREAD_COLOR);
  if (image.empty()) {
    throw Error(mesh_path + ": its texture image " + file.string() +
                " is missing or cannot be read");
  }
  return image;
}

// Bilinear sample of a BGR image at texture coordinate (u, v), repeated
// outside [0, 1]; v runs upwards (assimp's convention), rows downwards.
Eigen::Vector3f SampleTexture(const cv::Mat& image, const Eigen::Vector2f& uv) {
  const double u = uv.x() - std::floor(uv.x());
  const double v = uv.y() - std::floor(uv.y());
  const double x = u * image.cols - 0.5;
  const double y = (1.0 - v) * image.rows - 0.5;
  const int x0 = static_cast<int>(std::floor(x));
  const int y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0;
  const double fy = y - y0;
  Eigen::Vector3d rgb = Eigen::Vector3d::Zero();
  for (int dy = 0; dy < 2; ++dy) {
    for (int dx = 0; dx < 2; ++dx) {
      const int col = ((x0 + dx) % image.cols + image.cols) % image.cols;
      const int row = ((y0 + dy) % image.rows + image.rows) % image.rows;
      const double weight = (dx ? fx : 1.0 - fx) * (dy ? fy : 1.0 - fy);
      const cv::Vec3b& bgr = image.at<cv::Vec3b>(row, col);
      rgb += weight * Eigen::Vector3d(bgr[2], bgr[1], bgr[0]);
    }
  }
  return (rgb / 255.0).cast<float>();
}

// Splits every triangle into 4 at its edge midpoints (one new vertex per
// edge, shared by the triangles on both sides, so no crack opens).
void Subdivide(RawMesh* raw) {
  std::map<std::pair<int, int>, int> midpoints;
  const auto midpoint = [raw, &midpoints](int a, int b) {
    const std::pair<int, int> edge(std::min(a, b), std::max(a, b));
    const auto found = midpoints.find(edge);
    if (found != midpoints.end()) return found->second;
    const int index = static_cast<int>(raw->mesh.vertices_mm.size());
    raw->mesh.vertices_mm.push_back(
        0.5f * (raw->mesh.vertices_mm[a] + raw->mesh.vertices_mm[b]));
    raw->uv.push_back(0.5f * (raw->uv[a] + raw->uv[b]));
    raw->texture.push_back(raw->texture[a]);
    raw->color.push_back(0.5f * (raw->color[a] + raw->color[b]));
    midpoints.emplace(edge, index);
    return index;
  };
  std::vector<Eigen::Vector3i> triangles;
  triangles.reserve(4 * raw->mesh.triangles.size());
  for (const Eigen::Vector3i& t : raw->mesh.triangles) {
    const int ab = midpoint(t[0], t[1]);
    const int bc = midpoint(t[1], t[2]);
    const int ca = midpoint(t[2], t[0]);
    triangles.emplace_back(t[0], ab, ca);
    triangles.emplace_back(ab, t[1], bc);
    triangles.emplace_back(ca, bc, t[2]);
    triangles.emplace_back(ab, bc, ca);
  }
  raw->mesh.triangles = std::move(triangles);
}

double MeanEdgeMm(const Mesh& mesh) {
  double sum = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      sum += (mesh.vertices_mm[t[k]] - mesh.vertices_mm[t[(k + 1) % 3]]).norm();
    }
  }
  return sum / (3.0 * std::max<size_t>(1, mesh.triangles.size()));
}

}  // namespace

MeshUnit ParseMeshUnit(const std::string& flag_name, const std::string& text) {
  if (text == "mm") return MeshUnit::kMillimetre;
  if (text == "m") return MeshUnit::kMetre;
  throw Error("--" + flag_name + " must be mm or m, not '" + text + "'");
}

ImportedMesh ImportMesh(const std::string& path, MeshUnit unit) {
  if (!fs::is_regular_file(path)) throw Error(path + ": mesh file missing");
  Assimp::Importer importer;
  // Parts placed in the scene's frame, corners of equal attributes joined;
  // polygons are fanned below (assimp's triangulation aborts on some
  // malformed face lists, see ReadMesh).
  const unsigned int flags = aiProcess_ValidateDataStructure |
                             aiProcess_JoinIdenticalVertices |
                             aiProcess_PreTransformVertices;
  const aiScene* scene = importer.ReadFile(path, flags);
  if (scene == nullptr) {
    throw Error(path + ": unreadable mesh (" +
                std::string(importer.GetErrorString()) + ")");
  }
  const float scale = unit == MeshUnit::kMetre ? 1000.0f : 1.0f;

  RawMesh raw;
  std::vector<cv::Mat> textures;
  std::vector<std::string> texture_names;
  bool any_vertex_colors = false;
  bool any_material_color = false;
  for (unsigned int m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& part = *scene->mMeshes[m];
    const aiMaterial* material = part.mMaterialIndex < scene->mNumMaterials
                                     ? scene->mMaterials[part.mMaterialIndex]
                                     : nullptr;
    int texture = -1;
    if (material != nullptr && part.HasTextureCoords(0) &&
        !part.HasVertexColors(0)) {
      std::string name;
      cv::Mat image = LoadDiffuseTexture(*scene, *material, path, &name);
      if (!image.empty()) {
        texture = static_cast<int>(textures.size());
        textures.push_back(image);
        texture_names.push_back(name);
      }
    }
    // assimp gives a part without a material its own default one, whose
    // colour is no colour of the file: AI_DEFAULT_MATERIAL_NAME (OBJ, STL)
    // or an unnamed white one (PLY).
    aiString material_name;
    if (material != nullptr) material->Get(AI_MATKEY_NAME, material_name);
    const std::string name = material_name.C_Str();
    const bool assimp_default =
        name.empty() || name == AI_DEFAULT_MATERIAL_NAME;
    aiColor4D diffuse(0.7f, 0.7f, 0.7f, 1.0f);
    const bool has_diffuse =
        material != nullptr && !assimp_default &&
        aiGetMaterialColor(material, AI_MATKEY_COLOR_DIFFUSE, &diffuse) ==
            AI_SUCCESS;
    if (!has_diffuse) diffuse = aiColor4D(0.7f, 0.7f, 0.7f, 1.0f);
    const int offset = static_cast<int>(raw.mesh.vertices_mm.size());
    for (unsigned int v = 0; v < part.mNumVertices; ++v) {
      const aiVector3D& p = part.mVertices[v];
      raw.mesh.vertices_mm.emplace_back(scale * p.x, scale * p.y, scale * p.z);
      raw.uv.emplace_back(texture >= 0
                              ? Eigen::Vector2f(part.mTextureCoords[0][v].x,
                                                part.mTextureCoords[0][v].y)
                              : Eigen::Vector2f::Zero());
      raw.texture.push_back(texture);
      if (part.HasVertexColors(0)) {
        const aiColor4D& c = part.mColors[0][v];
        raw.color.emplace_back(c.r, c.g, c.b);
      } else {
        raw.color.emplace_back(diffuse.r, diffuse.g, diffuse.b);
      }
    }
    any_vertex_colors = any_vertex_colors || part.HasVertexColors(0);
    any_material_color = any_material_color || (has_diffuse && texture < 0);
    for (unsigned int f = 0; f < part.mNumFaces; ++f) {
      const aiFace& face = part.mFaces[f];
      for (unsigned int i = 0; i < face.mNumIndices; ++i) {
        if (face.mIndices[i] >= part.mNumVertices) {
          throw Error(path + ": face " + std::to_string(f) +
                      " indexes vertex " + std::to_string(face.mIndices[i]) +
                      " of " + std::to_string(part.mNumVertices));
        }
      }
      for (unsigned int i = 1; i + 1 < face.mNumIndices; ++i) {
        raw.mesh.triangles.emplace_back(
            offset + static_cast<int>(face.mIndices[0]),
            offset + static_cast<int>(face.mIndices[i]),
            offset + static_cast<int>(face.mIndices[i + 1]));
      }
    }
  }
  if (raw.mesh.triangles.empty()) throw Error(path + ": mesh has no faces");
  for (const Eigen::Vector3f& v : raw.mesh.vertices_mm) {
    if (!v.allFinite()) throw Error(path + ": mesh has non-finite vertices");
  }
  if (MeshDiameterMm(raw.mesh) <= 0.0) {
    throw Error(path + ": all vertices of the mesh are at one point");
  }

  ImportedMesh imported;
  if (!textures.empty()) {
    const ModelInfo info = ModelInfoFromMesh(raw.mesh);
    const double target_edge_mm = kTargetEdgeOfDiagonal * info.size_mm.norm();
    while (MeanEdgeMm(raw.mesh) > target_edge_mm &&
           4 * raw.mesh.num_triangles() <= kMaxTexturedTriangles) {
      Subdivide(&raw);
      ++imported.subdivisions;
    }
  }
  Mesh& mesh = raw.mesh;
  const bool colored =
      any_vertex_colors || !textures.empty() || any_material_color;
  if (colored) {
    mesh.colors.resize(mesh.vertices_mm.size());
    for (size_t v = 0; v < mesh.vertices_mm.size(); ++v) {
      mesh.colors[v] = raw.texture[v] >= 0
                           ? SampleTexture(textures[raw.texture[v]], raw.uv[v])
                           : raw.color[v];
    }
  }
  if (!textures.empty()) {
    imported.color_source = "texture " + texture_names.front();
  } else if (any_vertex_colors) {
    imported.color_source = "vertex colours";
  } else if (any_material_color) {
    imported.color_source = "material colour";
  } else {
    imported.color_source = "none";
  }
  // Normals from the geometry: a file's own normals do not survive the
  // subdivision, and some files carry none.
  mesh.normals = VertexNormals(mesh);
  imported.mesh = std::move(mesh);
  return imported;
}

std::string UnitWarning(const std::string& path, double diameter_mm) {
  if (diameter_mm >= 5.0 && diameter_mm <= 5000.0) return "";
  std::ostringstream text;
  text << path << ": diameter " << diameter_mm << " mm "
       << (diameter_mm < 5.0 ? "is below 5 mm" : "is above 5 m")
       << ": is the mesh in another unit? (--mesh_unit=mm|m)";
  return text.str();
}

}  // namespace posesynth
