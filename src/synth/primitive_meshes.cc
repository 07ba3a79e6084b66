#include "posesynth/synth/primitive_meshes.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

Eigen::Vector3f Clamp01(const Eigen::Vector3f& c) {
  return c.cwiseMax(0.0f).cwiseMin(1.0f);
}

Eigen::Vector3f RandomColor(Rng& rng) {
  return Eigen::Vector3f(rng.Uniform(), rng.Uniform(), rng.Uniform());
}

Eigen::Vector3f Jitter(const Eigen::Vector3f& c, double sigma, Rng& rng) {
  return Clamp01(c + Eigen::Vector3f(rng.Gaussian(0, sigma),
                                     rng.Gaussian(0, sigma),
                                     rng.Gaussian(0, sigma)));
}

// Appends a grid of n x n quads spanning origin + [0,1] u + [0,1] v with
// normal `normal` (u x v must point along it).
void AddGrid(const Eigen::Vector3f& origin, const Eigen::Vector3f& u,
             const Eigen::Vector3f& v, const Eigen::Vector3f& normal, int n,
             const Eigen::Vector3f& color, double color_sigma, Rng& rng,
             Mesh* mesh) {
  const int base = static_cast<int>(mesh->vertices_mm.size());
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      mesh->vertices_mm.push_back(origin + u * (float(i) / n) +
                                  v * (float(j) / n));
      mesh->normals.push_back(normal);
      mesh->colors.push_back(Jitter(color, color_sigma, rng));
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = base + j * (n + 1) + i;
      const int b = a + 1, c = a + n + 1, d = c + 1;
      mesh->triangles.emplace_back(a, b, d);
      mesh->triangles.emplace_back(a, d, c);
    }
  }
}

// Multi-scale value noise in [0, 1] on an n x n grid (bilinear octaves).
std::vector<float> ValueNoise(int n, Rng& rng) {
  std::vector<float> out(static_cast<size_t>(n) * n, 0.0f);
  float amplitude = 1.0f, total = 0.0f;
  for (int cells = 2; cells <= n; cells *= 2) {
    std::vector<float> lattice(static_cast<size_t>(cells + 1) * (cells + 1));
    for (float& x : lattice) x = static_cast<float>(rng.Uniform());
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        const float fx = float(x) / n * cells, fy = float(y) / n * cells;
        const int ix = std::min(int(fx), cells - 1);
        const int iy = std::min(int(fy), cells - 1);
        const float ax = fx - ix, ay = fy - iy;
        auto at = [&](int i, int j) { return lattice[j * (cells + 1) + i]; };
        const float value =
            (1 - ay) * ((1 - ax) * at(ix, iy) + ax * at(ix + 1, iy)) +
            ay * ((1 - ax) * at(ix, iy + 1) + ax * at(ix + 1, iy + 1));
        out[y * n + x] += amplitude * value;
      }
    }
    total += amplitude;
    amplitude *= 0.6f;
  }
  for (float& x : out) x /= total;
  return out;
}

}  // namespace

Mesh MakeBox(const Eigen::Vector3f& size_mm, const Eigen::Vector3f& base_color,
             Rng& rng, int cells_per_edge) {
  if ((size_mm.array() <= 0).any() || cells_per_edge < 1) {
    throw Error("MakeBox: edge lengths and cells_per_edge must be positive");
  }
  Mesh mesh;
  const Eigen::Vector3f h = size_mm / 2;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      Eigen::Vector3f normal = Eigen::Vector3f::Zero();
      normal[axis] = float(sign);
      Eigen::Vector3f u = Eigen::Vector3f::Zero(), v = Eigen::Vector3f::Zero();
      u[a1] = size_mm[a1];
      v[a2] = size_mm[a2];
      if (sign < 0) std::swap(u, v);  // keep u x v along the normal
      Eigen::Vector3f origin = -h;
      origin[axis] = sign * h[axis];
      AddGrid(origin, u, v, normal, cells_per_edge,
              Jitter(base_color, 0.05, rng), 0.02, rng, &mesh);
    }
  }
  return mesh;
}

Mesh MakeCylinder(float radius_mm, float height_mm,
                  const Eigen::Vector3f& base_color, Rng& rng, int segments) {
  if (radius_mm <= 0 || height_mm <= 0 || segments < 3) {
    throw Error("MakeCylinder: radius, height must be positive, segments >= 3");
  }
  Mesh mesh;
  const float h = height_mm / 2;
  const Eigen::Vector3f side_color = Jitter(base_color, 0.03, rng);
  const Eigen::Vector3f cap_color = Jitter(base_color, 0.08, rng);
  // Side: a ring of vertex pairs with radial normals.
  for (int i = 0; i <= segments; ++i) {
    const float angle = 2.0f * float(M_PI) * i / segments;
    const Eigen::Vector3f n(std::cos(angle), std::sin(angle), 0.0f);
    for (float z : {-h, h}) {
      mesh.vertices_mm.push_back(
          Eigen::Vector3f(radius_mm * n.x(), radius_mm * n.y(), z));
      mesh.normals.push_back(n);
      mesh.colors.push_back(Jitter(side_color, 0.02, rng));
    }
  }
  for (int i = 0; i < segments; ++i) {
    const int a = 2 * i, b = a + 1, c = a + 2, d = a + 3;
    mesh.triangles.emplace_back(a, c, d);
    mesh.triangles.emplace_back(a, d, b);
  }
  // Caps: fans around a centre vertex.
  for (int sign = -1; sign <= 1; sign += 2) {
    const Eigen::Vector3f n(0, 0, float(sign));
    const int centre = static_cast<int>(mesh.vertices_mm.size());
    mesh.vertices_mm.push_back(Eigen::Vector3f(0, 0, sign * h));
    mesh.normals.push_back(n);
    mesh.colors.push_back(cap_color);
    for (int i = 0; i < segments; ++i) {
      const float angle = 2.0f * float(M_PI) * i / segments;
      mesh.vertices_mm.push_back(Eigen::Vector3f(
          radius_mm * std::cos(angle), radius_mm * std::sin(angle), sign * h));
      mesh.normals.push_back(n);
      mesh.colors.push_back(Jitter(cap_color, 0.02, rng));
    }
    for (int i = 0; i < segments; ++i) {
      const int a = centre + 1 + i, b = centre + 1 + (i + 1) % segments;
      if (sign > 0) {
        mesh.triangles.emplace_back(centre, a, b);
      } else {
        mesh.triangles.emplace_back(centre, b, a);
      }
    }
  }
  return mesh;
}

Mesh MakeTexturedPlane(float size_mm, int cells, Rng& rng) {
  if (size_mm <= 0 || cells < 1) {
    throw Error("MakeTexturedPlane: size and cells must be positive");
  }
  const int n = cells + 1;  // vertices per side
  const Eigen::Vector3f c0 = RandomColor(rng), c1 = RandomColor(rng);
  const int pattern = rng.UniformInt(0, 3);
  std::vector<float> noise = ValueNoise(n, rng);
  const int period = rng.UniformInt(2, 12);
  const float angle = static_cast<float>(rng.Uniform(0, M_PI));
  const float ca = std::cos(angle), sa = std::sin(angle);

  Mesh mesh;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      float t = noise[y * n + x];
      if (pattern == 1) {  // checkers, softened by the noise
        t = 0.8f * float(((x / period) + (y / period)) % 2) + 0.2f * t;
      } else if (pattern == 2) {  // stripes at a random angle (wood, cloth)
        const float s = (ca * x + sa * y) / period;
        t = 0.7f * (0.5f + 0.5f * std::sin(2.0f * float(M_PI) * s)) + 0.3f * t;
      } else if (pattern == 3) {  // speckle
        t = 0.5f * t + 0.5f * static_cast<float>(rng.Uniform());
      }
      mesh.vertices_mm.push_back(
          Eigen::Vector3f(size_mm * (float(x) / cells - 0.5f),
                          size_mm * (float(y) / cells - 0.5f), 0.0f));
      mesh.normals.push_back(Eigen::Vector3f::UnitZ());
      mesh.colors.push_back(Clamp01((1 - t) * c0 + t * c1));
    }
  }
  for (int y = 0; y < cells; ++y) {
    for (int x = 0; x < cells; ++x) {
      const int a = y * n + x, b = a + 1, c = a + n, d = c + 1;
      mesh.triangles.emplace_back(a, b, d);
      mesh.triangles.emplace_back(a, d, c);
    }
  }
  return mesh;
}

Mesh MakeRandomPrimitive(Rng& rng) {
  const Eigen::Vector3f color = RandomColor(rng);
  if (rng.Uniform() < 0.5) {
    const Eigen::Vector3f size(rng.Uniform(30, 160), rng.Uniform(30, 160),
                               rng.Uniform(30, 250));
    return MakeBox(size, color, rng);
  }
  const float radius = static_cast<float>(rng.Uniform(15, 60));
  const float height = static_cast<float>(rng.Uniform(30, 250));
  return MakeCylinder(radius, height, color, rng);
}

}  // namespace posesynth
