#include "dgpc/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <system_error>
#include <fstream>
#include <sstream>
#include <string>

#define TINYOBJLOADER_USE_DOUBLE
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>

#include "dgpc/errors.h"

namespace dgpc {

namespace {

std::string lower_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// tinyobjloader's number parser can be one unit in the last place off, so the
// `v` records are read again with the correctly rounded std::from_chars. The
// structure (faces, groups, negative indices) stays tinyobjloader's, but it drops
// faces of fewer than 3 vertices silently, which would renumber every later face:
// those are refused here, naming the line.
void reread_coordinates(const std::string& path, std::vector<glm::dvec3>& positions) {
  std::ifstream in(path, std::ios::binary);
  std::vector<glm::dvec3> exact;
  exact.reserve(positions.size());
  std::string line;
  int line_no = 0, face = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const char* p = line.data();
    const char* end = p + line.size();
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
    if (end - p >= 1 && p[0] == 'f' && (end - p == 1 || p[1] == ' ' || p[1] == '\t')) {
      std::istringstream tokens(std::string(p + 1, end));
      std::string token;
      int count = 0;
      while (tokens >> token && token[0] != '#') ++count;
      if (count < 3)
        throw InvalidInput(path + ":" + std::to_string(line_no) + ": face " + std::to_string(face) + " has " +
                           std::to_string(count) + " vertices; a face needs at least 3");
      ++face;
      continue;
    }
    if (end - p < 2 || p[0] != 'v' || (p[1] != ' ' && p[1] != '\t')) continue;
    ++p;
    glm::dvec3 xyz(0.0);
    for (int k = 0; k < 3; ++k) {
      while (p < end && (*p == ' ' || *p == '\t')) ++p;
      if (p < end && *p == '+') ++p;
      const auto parsed = std::from_chars(p, end, xyz[k]);
      if (parsed.ec != std::errc()) return;  // unusual syntax: keep tinyobjloader's values
      p = parsed.ptr;
    }
    exact.push_back(xyz);
  }
  if (exact.size() == positions.size()) positions = std::move(exact);
}

// === OBJ through Debian's tinyobjloader, in double precision, untriangulated.
MeshArrays read_obj(const std::string& path) {
  tinyobj::ObjReaderConfig config;
  config.triangulate = false;
  config.vertex_color = false;
  config.mtl_search_path = "";
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) {
    std::string why = reader.Error();
    while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
    std::replace(why.begin(), why.end(), '\n', ' ');
    throw InvalidInput(path + ": " + (why.empty() ? "cannot read OBJ" : why));
  }
  MeshArrays mesh;
  const auto& v = reader.GetAttrib().vertices;
  mesh.positions.resize(v.size() / 3);
  for (size_t i = 0; i < mesh.positions.size(); ++i) mesh.positions[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  reread_coordinates(path, mesh.positions);
  mesh.face_offsets.push_back(0);
  for (const auto& shape : reader.GetShapes()) {
    size_t corner = 0;
    for (const auto count : shape.mesh.num_face_vertices) {
      for (unsigned k = 0; k < count; ++k) mesh.face_vertices.push_back(shape.mesh.indices[corner + k].vertex_index);
      corner += count;
      mesh.face_offsets.push_back(static_cast<int>(mesh.face_vertices.size()));
    }
  }
  return mesh;
}

// === OFF: header, counts, vertices, faces; '#' comments and extra columns ignored.
MeshArrays read_off(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInput(path + ": cannot open file");
  int line_no = 0;
  std::string line;
  std::istringstream tokens;
  // Next line with content, comments stripped.
  auto next_line = [&]() {
    while (std::getline(in, line)) {
      ++line_no;
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      if (line.find_first_not_of(" \t\r") != std::string::npos) {
        tokens.clear();
        tokens.str(line);
        return true;
      }
    }
    throw InvalidInput(path + ": unexpected end of file after line " + std::to_string(line_no));
  };
  auto fail = [&](const std::string& what) { throw InvalidInput(path + ":" + std::to_string(line_no) + ": " + what); };

  next_line();
  std::string header;
  tokens >> header;
  if (header.size() < 3 || header.compare(header.size() - 3, 3, "OFF") != 0) fail("missing OFF header");
  long nv = -1, nf = -1, ne = 0;
  if (!(tokens >> nv)) {
    next_line();
    tokens >> nv;
  }
  if (!(tokens >> nf)) fail("expected vertex and face counts");
  tokens >> ne;
  if (nv < 0 || nf < 0 || nv > 1'000'000'000 || nf > 1'000'000'000) fail("invalid vertex or face count");

  MeshArrays mesh;
  mesh.positions.resize(nv);
  for (long i = 0; i < nv; ++i) {
    next_line();
    glm::dvec3& p = mesh.positions[i];
    if (!(tokens >> p.x >> p.y >> p.z)) fail("expected three coordinates for vertex " + std::to_string(i));
  }
  mesh.face_offsets.reserve(nf + 1);
  mesh.face_offsets.push_back(0);
  for (long f = 0; f < nf; ++f) {
    next_line();
    long k = 0;
    if (!(tokens >> k) || k < 0 || k > 1'000'000) fail("expected a vertex count for face " + std::to_string(f));
    for (long c = 0; c < k; ++c) {
      long index = 0;
      if (!(tokens >> index)) fail("face " + std::to_string(f) + " lists fewer than " + std::to_string(k) + " vertices");
      if (index < -1 || index > 2'000'000'000) fail("face " + std::to_string(f) + " has vertex index " + std::to_string(index));
      mesh.face_vertices.push_back(static_cast<int>(index));
    }
    mesh.face_offsets.push_back(static_cast<int>(mesh.face_vertices.size()));
  }
  return mesh;
}

}  // namespace

MeshArrays read_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  {
    std::ifstream probe(path);
    if (!probe) throw InvalidInput(path + ": cannot open file");
  }
  if (ext == "obj") return read_obj(path);
  if (ext == "off") return read_off(path);
  throw InvalidInput(path + ": unknown mesh format '." + ext + "' (expected .obj or .off)");
}

}  // namespace dgpc
