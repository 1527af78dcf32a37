#pragma once
// The file readers take a path, so a fuzz input is written to a file of this
// process's own (in /dev/shm when there is one) and read from there, as the CLI
// reads it; a mesh that reads is then built, as every caller does next.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <unistd.h>

#include "dgpc/errors.h"
#include "dgpc/mesh.h"
#include "dgpc/mesh_io.h"

namespace dgpc::fuzz {

inline std::string scratch_path(const char* extension) {
  const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  return std::string(dir) + "/dgpc-fuzz-" + std::to_string(getpid()) + "." + extension;
}

inline int read_and_build(const std::uint8_t* data, std::size_t size, const char* extension) {
  static const std::string path = scratch_path(extension);
  static const bool cleanup = std::atexit([] { std::remove(path.c_str()); }) == 0;
  (void)cleanup;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  try {
    MeshArrays a = read_mesh(path);
    const Mesh mesh(std::move(a.positions), std::move(a.face_offsets), std::move(a.face_vertices));
    (void)mesh.defects();
  } catch (const InvalidInput&) {
    // refused with a message: the expected outcome for malformed input
  }
  return 0;
}

}  // namespace dgpc::fuzz
