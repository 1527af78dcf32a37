#pragma once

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

}  // namespace dgpc
