// The wave grid of blender_scripts/bench_addon.py and bench_place.py, for the C++
// benchmarks: (N + 1)^2 vertices on [0, 1]^2 with z = 0.03 sin(6x) cos(4y), in float32
// like Blender's coordinates; N x N quads, or each quad split into two triangles.
#pragma once

#include <cmath>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "dgpc/mesh.h"

inline dgpc::Mesh wave_grid(int n, bool triangles = false) {
  const int w = n + 1;
  std::vector<glm::dvec3> positions;
  positions.reserve(static_cast<size_t>(w) * w);
  for (int j = 0; j < w; ++j)
    for (int i = 0; i < w; ++i) {
      const double x = static_cast<double>(i) / n, y = static_cast<double>(j) / n;
      positions.push_back(glm::dvec3(glm::vec3(x, y, 0.03 * std::sin(6 * x) * std::cos(4 * y))));
    }
  std::vector<int> offsets{0}, corners;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * w + i;
      if (triangles) {
        corners.insert(corners.end(), {a, a + 1, a + w + 1});
        offsets.push_back(static_cast<int>(corners.size()));
        corners.insert(corners.end(), {a, a + w + 1, a + w});
      } else {
        corners.insert(corners.end(), {a, a + 1, a + w + 1, a + w});
      }
      offsets.push_back(static_cast<int>(corners.size()));
    }
  return dgpc::Mesh(std::move(positions), std::move(offsets), std::move(corners));
}
