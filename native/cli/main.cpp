// dgpc command-line tool.
//
//   dgpc polar MESH (--vertex K | --edge A B T | --face F X Y Z) [--direction X Y Z]
//              [--radius R] [--eps E] [--repeat N] [--strict]
//   dgpc info MESH [--strict]
//   dgpc relax MESH (--vertex K | --edge A B T | --face F X Y Z) --radius R [--beta B]
//              [--iterations N] [--passes M] [--reproject original|previous] --output OUT.(obj|off)
//
// polar: stdout gets `index<TAB>r<TAB>theta` per reached vertex (17 significant
// digits); the last stderr line is `reached=N popped=M step_ratio=R ms=T`, T the
// median compute time over the repeats (file reading and adjacency excluded).
// relax: the paper's local resampling (Section 5.4) around the source; OUT gets the
// whole mesh, same vertex order and faces, coordinates in %.17g; the last stderr line
// is `moved=N kept=M min_angle_before=A min_angle_after=B max_surface_distance=D ms=T`
// (angles in degrees, D in mesh units, T the resampling's time).

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "dgpc/errors.h"
#include "dgpc/geodesic_polar.h"
#include "dgpc/mesh.h"
#include "dgpc/mesh_io.h"
#include "dgpc/resample.h"

namespace {

constexpr const char* kUsage =
    "usage: dgpc polar MESH (--vertex K | --edge A B T | --face F X Y Z) [--direction X Y Z]\n"
    "                  [--radius R] [--eps E] [--repeat N] [--strict]\n"
    "       dgpc info MESH [--strict]\n"
    "       dgpc relax MESH (--vertex K | --edge A B T | --face F X Y Z) --radius R [--beta B]\n"
    "                  [--iterations N] [--passes M] [--reproject original|previous] --output OUT.(obj|off)\n";

struct UsageError {
  std::string what;
};

class Args {
 public:
  Args(int argc, char** argv) : args_(argv + 1, argv + argc) {}
  bool done() const { return pos_ >= args_.size(); }
  std::string next(const std::string& what) {
    if (done()) throw UsageError{"missing " + what};
    return args_[pos_++];
  }
  double number(const std::string& option) {
    const std::string s = next("value for " + option);
    char* end = nullptr;
    const double x = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0') throw UsageError{option + " expects a number, got '" + s + "'"};
    return x;
  }
  int integer(const std::string& option) {
    const std::string s = next("value for " + option);
    char* end = nullptr;
    const long x = std::strtol(s.c_str(), &end, 10);
    if (end == s.c_str() || *end != '\0' || x < -2147483647L || x > 2147483647L)
      throw UsageError{option + " expects an integer, got '" + s + "'"};
    return static_cast<int>(x);
  }

 private:
  std::vector<std::string> args_;
  size_t pos_ = 0;
};

void report_defects(const dgpc::MeshDefects& d) {
  if (d.nonmanifold_edges)
    std::fprintf(stderr, "warning: %d non-manifold edges (shared by more than two faces) were cut\n", d.nonmanifold_edges);
  if (d.split_vertices)
    std::fprintf(stderr, "warning: %d non-manifold vertices were split into their separate fans\n", d.split_vertices);
  if (d.flipped_faces)
    std::fprintf(stderr, "warning: %d faces were oriented against their neighbours and were reoriented internally\n",
                 d.flipped_faces);
  if (d.orientation_cuts)
    std::fprintf(stderr, "warning: %d edges were cut where the surface is not orientable\n", d.orientation_cuts);
  if (d.coincident_vertices)
    std::fprintf(stderr, "warning: %d coincident_vertices (at the position of another vertex); --strict refuses them\n",
                 d.coincident_vertices);
  if (d.zero_length_edges)
    std::fprintf(stderr, "warning: %d zero_length_edges (their two vertices coincide)\n", d.zero_length_edges);
  if (d.duplicate_faces)
    std::fprintf(stderr, "warning: %d duplicate_faces (the vertex cycle of another face) were dropped\n",
                 d.duplicate_faces);
}

dgpc::Mesh load(const std::string& path, bool strict) {
  dgpc::MeshArrays arrays = dgpc::read_mesh(path);
  dgpc::MeshOptions options;
  options.strict = strict;
  return dgpc::Mesh(std::move(arrays.positions), std::move(arrays.face_offsets), std::move(arrays.face_vertices),
                    options);
}

// --vertex K | --edge A B T | --face F X Y Z: reads the source `opt` names into
// `source` (exactly one may be given) and returns true, or returns false for any
// other option.
bool source_option(Args& args, const std::string& opt, std::optional<dgpc::Source>& source) {
  std::optional<dgpc::Source> s;
  if (opt == "--vertex") {
    s = dgpc::Source::at_vertex(args.integer(opt));
  } else if (opt == "--edge") {
    const int a = args.integer(opt), b = args.integer(opt);
    s = dgpc::Source::on_edge(a, b, args.number(opt));
  } else if (opt == "--face") {
    const int f = args.integer(opt);
    const double x = args.number(opt), y = args.number(opt), z = args.number(opt);
    s = dgpc::Source::on_face(f, {x, y, z});
  } else {
    return false;
  }
  if (source) throw UsageError{"give exactly one of --vertex, --edge, --face"};
  source = s;
  return true;
}

int run_polar(Args& args) {
  const std::string path = args.next("MESH");
  std::optional<dgpc::Source> source;
  dgpc::GeodesicPolarOptions options;
  int repeat = 1;
  bool strict = false;
  while (!args.done()) {
    const std::string opt = args.next("option");
    if (source_option(args, opt, source)) {
    } else if (opt == "--direction") {
      const double x = args.number(opt), y = args.number(opt), z = args.number(opt);
      options.direction = glm::dvec3(x, y, z);
    } else if (opt == "--radius") {
      options.max_distance = args.number(opt);
    } else if (opt == "--eps") {
      options.eps = args.number(opt);
    } else if (opt == "--repeat") {
      repeat = args.integer(opt);
      if (repeat < 1) throw UsageError{"--repeat must be at least 1"};
    } else if (opt == "--strict") {
      strict = true;
    } else {
      throw UsageError{"unknown option '" + opt + "'"};
    }
  }
  if (!source) throw UsageError{"give one of --vertex K, --edge A B T, --face F X Y Z"};

  const dgpc::Mesh mesh = load(path, strict);
  dgpc::GeodesicPolarSolver solver(mesh);
  dgpc::PolarCoordinates result;
  std::vector<double> ms;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    result = solver.compute(*source, options);
    const auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  const double median = ms[ms.size() / 2];

  std::string out;
  out.reserve(result.vertices.size() * 48);
  char line[96];
  for (size_t k = 0; k < result.vertices.size(); ++k) {
    const int n = std::snprintf(line, sizeof line, "%d\t%.17g\t%.17g\n", result.vertices[k], result.distance[k],
                                result.angle[k]);
    out.append(line, n);
  }
  std::fwrite(out.data(), 1, out.size(), stdout);
  std::fflush(stdout);
  report_defects(mesh.defects());
  std::fprintf(stderr, "reached=%lld popped=%lld step_ratio=%.4f ms=%.3f\n",
               static_cast<long long>(result.stats.reached), static_cast<long long>(result.stats.popped),
               result.stats.step_ratio, median);
  return 0;
}

int run_info(Args& args) {
  const std::string path = args.next("MESH");
  bool strict = false;
  while (!args.done()) {
    const std::string opt = args.next("option");
    if (opt == "--strict") strict = true;
    else throw UsageError{"unknown option '" + opt + "'"};
  }
  const dgpc::Mesh mesh = load(path, strict);
  int boundary = 0;
  for (int i = 0; i < mesh.n_nodes(); ++i) boundary += mesh.node_is_boundary(i);
  std::printf("vertices=%d faces=%d corners=%d fans=%d boundary_fans=%d\n", mesh.n_vertices(), mesh.n_faces(),
              mesh.n_corners(), mesh.n_nodes(), boundary);
  report_defects(mesh.defects());
  return 0;
}

// === dgpc relax
std::string lower_extension(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// The whole mesh, in its own vertex and face order, as OBJ or OFF (by extension).
void write_mesh(const dgpc::Mesh& mesh, const std::string& path) {
  const bool off = lower_extension(path) == "off";
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) throw dgpc::InvalidInput("cannot write '" + path + "'");
  std::string out;
  char line[128];
  if (off) out += "OFF\n" + std::to_string(mesh.n_vertices()) + " " + std::to_string(mesh.n_faces()) + " 0\n";
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const glm::dvec3& p = mesh.position(v);
    const char* format = off ? "%.17g %.17g %.17g\n" : "v %.17g %.17g %.17g\n";
    out.append(line, std::snprintf(line, sizeof line, format, p.x, p.y, p.z));
  }
  for (int f = 0; f < mesh.n_faces(); ++f) {
    out += off ? std::to_string(mesh.face_size(f)) : std::string("f");
    for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c)
      out += " " + std::to_string(mesh.corner_vertex(c) + (off ? 0 : 1));
    out += "\n";
  }
  const bool ok = std::fwrite(out.data(), 1, out.size(), file) == out.size();
  if (std::fclose(file) != 0 || !ok) throw dgpc::InvalidInput("cannot write '" + path + "'");
}

int run_relax(Args& args) {
  const std::string path = args.next("MESH");
  std::optional<dgpc::Source> source;
  dgpc::RelaxOptions options;
  bool has_radius = false;
  std::string output;
  while (!args.done()) {
    const std::string opt = args.next("option");
    if (source_option(args, opt, source)) {
    } else if (opt == "--radius") {
      options.radius = args.number(opt);
      has_radius = true;
    } else if (opt == "--beta") {
      options.beta = args.number(opt);
    } else if (opt == "--iterations") {
      options.iterations = args.integer(opt);
    } else if (opt == "--passes") {
      options.passes = args.integer(opt);
    } else if (opt == "--reproject") {
      const std::string mode = args.next("value for --reproject");
      if (mode == "original") options.reproject = dgpc::Reproject::Original;
      else if (mode == "previous") options.reproject = dgpc::Reproject::Previous;
      else throw UsageError{"--reproject expects original or previous, got '" + mode + "'"};
    } else if (opt == "--output") {
      output = args.next("value for --output");
    } else {
      throw UsageError{"unknown option '" + opt + "'"};
    }
  }
  if (!source) throw UsageError{"give one of --vertex K, --edge A B T, --face F X Y Z"};
  if (!has_radius) throw UsageError{"relax needs --radius R"};
  if (output.empty()) throw UsageError{"relax needs --output OUT.obj or OUT.off"};
  const std::string ext = lower_extension(output);
  if (ext != "obj" && ext != "off") throw UsageError{"--output must end in .obj or .off, got '" + output + "'"};

  dgpc::Mesh mesh = load(path, false);
  const auto t0 = std::chrono::steady_clock::now();
  const dgpc::RelaxResult result = dgpc::relax(mesh, *source, options);
  const auto t1 = std::chrono::steady_clock::now();
  mesh.update_positions(result.vertices, result.positions);
  write_mesh(mesh, output);
  report_defects(mesh.defects());
  const dgpc::RelaxStats& st = result.stats;
  std::fprintf(stderr,
               "moved=%d kept=%d min_angle_before=%.6f min_angle_after=%.6f max_surface_distance=%.3g ms=%.3f\n",
               st.moved, st.kept, st.before.min_angle, st.after.min_angle, st.max_surface_distance,
               std::chrono::duration<double, std::milli>(t1 - t0).count());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args args(argc, argv);
  try {
    const std::string command = args.next("command");
    if (command == "polar") return run_polar(args);
    if (command == "info") return run_info(args);
    if (command == "relax") return run_relax(args);
    if (command == "-h" || command == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    throw UsageError{"unknown command '" + command + "'"};
  } catch (const UsageError& e) {
    std::fprintf(stderr, "dgpc: %s (see dgpc --help)\n", e.what.c_str());
    return 2;
  } catch (const dgpc::InvalidInput& e) {
    std::fprintf(stderr, "dgpc: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dgpc: error: %s\n", e.what());
    return 1;
  }
}
