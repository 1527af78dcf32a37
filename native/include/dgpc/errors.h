#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace dgpc {

/// Thrown for input that the library refuses: malformed meshes, sources that
/// are not on the mesh, options out of range. The message names the face,
/// vertex, edge or argument at fault. pybind11 maps it to `ValueError`.
class InvalidInput : public std::invalid_argument {
 public:
  explicit InvalidInput(const std::string& what) : std::invalid_argument(what) {}
};

/// A number for an error message: shortest %g form that round-trips enough to
/// name it (std::to_string prints 1e-160 as 0.000000).
inline std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

}  // namespace dgpc
