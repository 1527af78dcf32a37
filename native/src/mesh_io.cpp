#include "dgpc/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <system_error>

#include "dgpc/errors.h"

namespace dgpc {

namespace {

std::string lower_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// The whitespace-separated tokens of [p, end) up to a '#' comment.
class Tokens {
 public:
  Tokens(const char* p, const char* end) : p_(p), end_(end) {}
  bool next(const char*& b, const char*& e) {
    while (p_ < end_ && is_space(*p_)) ++p_;
    if (p_ == end_ || *p_ == '#') return false;
    b = p_;
    while (p_ < end_ && !is_space(*p_) && *p_ != '#') ++p_;
    e = p_;
    return true;
  }

 private:
  const char* p_;
  const char* end_;
};

// A whole token as a double, correctly rounded (std::from_chars); a leading '+' is allowed.
std::errc parse_double(const char* b, const char* e, double& x) {
  if (b < e && *b == '+') {
    ++b;
    if (b < e && *b == '-') return std::errc::invalid_argument;
  }
  const auto r = std::from_chars(b, e, x);
  return r.ec == std::errc() && r.ptr != e ? std::errc::invalid_argument : r.ec;
}

// === OBJ: `v` and `f` records, read strictly by our own reader. `f` corners may
// be `v`, `v/vt`, `v//vn` or `v/vt/vn`; indices are 1-based or negative (relative
// to the vertices read so far). `vt`, `vn`, groups, materials, lines and other
// records are ignored. Anything malformed is refused naming the line: a vertex
// with fewer than 3 coordinates or a non-numeric one, a face with fewer than 3
// corners, an index of 0, before the first vertex or beyond 32 bits (one past the
// last vertex is left to Mesh, which names the face). Faces of any size
// are kept whole.
MeshArrays read_obj(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(path + ": cannot open file");
  MeshArrays mesh;
  mesh.face_offsets.push_back(0);
  int face = 0;
  std::string line;
  long line_no = 0;
  auto fail = [&](const std::string& what) { throw InvalidInput(path + ":" + std::to_string(line_no) + ": " + what); };
  auto quote = [](const char* b, const char* e) { return "'" + std::string(b, e) + "'"; };
  while (std::getline(in, line)) {
    ++line_no;
    Tokens tokens(line.data(), line.data() + line.size());
    const char *b, *e;
    if (!tokens.next(b, e)) continue;
    const std::string keyword(b, e);
    if (keyword == "v") {
      glm::dvec3 xyz(0.0);
      int count = 0;
      while (tokens.next(b, e)) {
        double x = 0.0;
        const std::errc ec = parse_double(b, e, x);
        if (ec == std::errc::result_out_of_range) fail("vertex coordinate " + quote(b, e) + " is out of range");
        if (ec != std::errc()) fail("vertex coordinate " + quote(b, e) + " is not a number");
        if (count < 3) xyz[count] = x;
        ++count;  // a 4th (w) or 4th-6th (colour) column is allowed and ignored
      }
      if (count < 3)
        fail("vertex " + std::to_string(mesh.positions.size()) + " has " + std::to_string(count) +
             " coordinates; expected x y z");
      mesh.positions.push_back(xyz);
    } else if (keyword == "f") {
      const size_t begin = mesh.face_vertices.size();
      while (tokens.next(b, e)) {
        const char* slash = std::find(b, e, '/');
        const char* p = b;
        if (p < slash && *p == '+') ++p;
        long long index = 0;
        const auto r = std::from_chars(p, slash, index);
        if (p == slash || r.ptr != slash || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range))
          fail("face " + std::to_string(face) + " has corner " + quote(b, e) + ", not a vertex index");
        const long long defined = static_cast<long long>(mesh.positions.size());
        if (r.ec == std::errc::result_out_of_range || index > std::numeric_limits<int>::max() ||
            index < -defined || index == 0)
          fail("face " + std::to_string(face) + " has vertex index " + std::string(b, slash) +
               (index == 0 ? " (OBJ indices start at 1)" : index < 0 ? ", before the first vertex" : ", beyond 32 bits"));
        mesh.face_vertices.push_back(static_cast<int>(index > 0 ? index - 1 : defined + index));
      }
      const size_t count = mesh.face_vertices.size() - begin;
      if (count < 3)
        fail("face " + std::to_string(face) + " has " + std::to_string(count) + " vertices; a face needs at least 3");
      if (mesh.face_vertices.size() > static_cast<size_t>(std::numeric_limits<int>::max()))
        fail("more than 2^31 - 1 face corners");
      mesh.face_offsets.push_back(static_cast<int>(mesh.face_vertices.size()));
      ++face;
    }
  }
  if (in.bad()) throw InvalidInput(path + ": read error");
  // Positive indices past the last vertex are left to Mesh, which names the face.
  return mesh;
}

// === OFF: header, counts, vertices, faces; '#' comments and extra columns ignored.
MeshArrays read_off(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(path + ": cannot open file");
  in.seekg(0, std::ios::end);
  const long long file_size = static_cast<long long>(in.tellg());
  in.seekg(0, std::ios::beg);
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
  // Before allocating: a vertex takes at least 6 bytes ("0 0 0\n") and a face at
  // least 8 ("3 0 1 2\n"), so the counts cannot exceed what the file can hold.
  const long long rest = file_size - static_cast<long long>(in.tellg());
  if (6LL * nv + 8LL * nf > rest + 1)
    fail("the header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
         " faces, more than the remaining " + std::to_string(rest) + " bytes of the file can hold");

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
      if (index < 0 || index >= nv)
        fail("face " + std::to_string(f) + " has vertex index " + std::to_string(index) + ", out of range for " +
             std::to_string(nv) + " vertices");
      mesh.face_vertices.push_back(static_cast<int>(index));
    }
    if (mesh.face_vertices.size() > static_cast<size_t>(std::numeric_limits<int>::max()))
      fail("more than 2^31 - 1 face corners");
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
