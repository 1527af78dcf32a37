#include "dgpc/mesh_io.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "dgpc/mesh.h"
#include "test_support.h"

namespace dgpc::test {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(MeshIo, ObjKeepsPolygonsOrderAndPrecision) {
  const std::string path = write_temp("poly.obj",
                                      "# a quad and a triangle\n"
                                      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.10000000000000001 2 0\n"
                                      "vt 0 0\nvn 0 0 1\n"
                                      "f 1/1/1 2/1/1 3/1/1 4/1/1\nf -2 -1 -5\n");
  const MeshArrays m = read_mesh(path);
  ASSERT_EQ(m.positions.size(), 5u);
  EXPECT_EQ(m.positions[4].x, 0.10000000000000001);  // read in double precision
  EXPECT_EQ(m.face_offsets, (std::vector<int>{0, 4, 7}));
  EXPECT_EQ(m.face_vertices, (std::vector<int>{0, 1, 2, 3, 3, 4, 0}));
}

TEST(MeshIo, OffWithCommentsAndColors) {
  const std::string path = write_temp("mesh.off",
                                      "OFF\n# comment\n4 2 0\n0 0 0\n1 0 0\n1 1 0 # trailing\n0 1 0\n"
                                      "3 0 1 2 255 0 0\n3 0 2 3\n");
  const MeshArrays m = read_mesh(path);
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.face_offsets, (std::vector<int>{0, 3, 6}));
  EXPECT_EQ(m.face_vertices, (std::vector<int>{0, 1, 2, 0, 2, 3}));
}

TEST(MeshIo, ErrorsNameTheFileAndLine) {
  expect_invalid([] { read_mesh("/nonexistent/mesh.obj"); }, "/nonexistent/mesh.obj: cannot open file");
  expect_invalid([] { read_mesh(write_temp("mesh.ply", "ply\n")); }, "unknown mesh format '.ply'");
  expect_invalid([] { read_mesh(write_temp("bad.off", "OFF\n3 1 0\n0 0 0\n1 0    \n0 1 0\n3 0 1 2\n")); }, "bad.off:4: expected three coordinates for vertex 1");
  expect_invalid([] { read_mesh(write_temp("short.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1    \n")); },
                 "face 0 lists fewer than 3 vertices");
  expect_invalid([] { read_mesh(write_temp("head.off", "PLY\n")); }, "missing OFF header");
  expect_invalid([] { read_mesh(write_temp("line.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n")); },
                 "line.obj:5: face 1 has 2 vertices");
}

// tinyobjloader stored face sizes in 8 bits: a 300-gon kept 44 corners.
TEST(MeshIo, ObjFacesOfAnySizeStayWhole) {
  std::string text;
  const int n = 300;
  for (int k = 0; k < n; ++k)
    text += "v " + std::to_string(std::cos(2 * kPi * k / n)) + " " + std::to_string(std::sin(2 * kPi * k / n)) + " 0\n";
  text += "f";
  for (int k = 1; k <= n; ++k) text += " " + std::to_string(k);
  text += "\n";
  const MeshArrays m = read_mesh(write_temp("ngon.obj", text));
  ASSERT_EQ(m.face_offsets, (std::vector<int>{0, n}));
  for (int k = 0; k < n; ++k) EXPECT_EQ(m.face_vertices[k], k);
  EXPECT_EQ(Mesh(m.positions, m.face_offsets, m.face_vertices).n_corners(), n);
}

TEST(MeshIo, ObjCornerFormsAndRelativeIndices) {
  const MeshArrays m = read_mesh(write_temp("forms.obj",
                                            "o thing\ng part\nusemtl x\ns 1\n"
                                            "v 0 0 0\nv 1 0 0 1.0\nv +1 1 0 0.5 0.5 0.5\nv 0 1e0 0\n"
                                            "vt 0 0\nvn 0 0 1\n"
                                            "f 1/1/1 2/1 3//1 4\n"
                                            "v 2 0 0  # a comment\n"
                                            "f -4/-1/-1 -1 -3 # relative to the five vertices so far\n"
                                            "l 1 2\n"));
  ASSERT_EQ(m.positions.size(), 5u);
  EXPECT_EQ(m.positions[2], glm::dvec3(1, 1, 0));
  EXPECT_EQ(m.positions[4], glm::dvec3(2, 0, 0));
  EXPECT_EQ(m.face_offsets, (std::vector<int>{0, 4, 7}));
  EXPECT_EQ(m.face_vertices, (std::vector<int>{0, 1, 2, 3, 1, 4, 2}));
}

// Indices past 2^32 wrapped (f 1 2 4294967299 read as f 1 2 3); `v 1 0` and
// `v 0 0 abc` were read with 0 for the missing coordinate.
TEST(MeshIo, ObjMalformedRecordsAreRefusedByLine) {
  const std::string three = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  expect_invalid([&] { read_mesh(write_temp("wrap.obj", three + "f 1 2 4294967299\n")); },
                 "wrap.obj:4: face 0 has vertex index 4294967299, beyond 32 bits");
  expect_invalid([&] { read_mesh(write_temp("huge.obj", three + "f 1 2 99999999999999999999999\n")); },
                 "huge.obj:4: face 0 has vertex index 99999999999999999999999");
  expect_invalid([&] { read_mesh(write_temp("two.obj", "v 0 0 0\nv 1 0\n")); },
                 "two.obj:2: vertex 1 has 2 coordinates; expected x y z");
  expect_invalid([&] { read_mesh(write_temp("abc.obj", "v 0 0 abc\n")); }, "abc.obj:1: vertex coordinate 'abc' is not a number");
  expect_invalid([&] { read_mesh(write_temp("half.obj", "v 0 0 1x\n")); }, "half.obj:1: vertex coordinate '1x' is not a number");
  expect_invalid([&] { read_mesh(write_temp("zero.obj", three + "f 0 1 2\n")); }, "zero.obj:4: face 0 has vertex index 0");
  expect_invalid([&] { read_mesh(write_temp("before.obj", three + "f -4 1 2\n")); },
                 "before.obj:4: face 0 has vertex index -4, before the first vertex");
  expect_invalid([&] { read_mesh(write_temp("corner.obj", three + "f 1 2 x/1\n")); },
                 "corner.obj:4: face 0 has corner 'x/1', not a vertex index");
  expect_invalid([&] { read_mesh(write_temp("range.obj", three + "v 1e999 0 0\n")); }, "range.obj:4: vertex coordinate '1e999' is out of range");
  // One past the last vertex is Mesh's to name.
  const MeshArrays m = read_mesh(write_temp("past.obj", three + "f 1 2 4\n"));
  expect_invalid([&] { Mesh(m.positions, m.face_offsets, m.face_vertices); }, "face 0 uses vertex 3, out of range");
}

// A 22-byte OFF header of 1e9 vertices allocated 23 GB and ran 89 s to bad_alloc.
TEST(MeshIo, OffCountsAreCheckedAgainstTheFileSize) {
  expect_invalid([] { read_mesh(write_temp("big.off", "OFF\n1000000000 1 0\n")); },
                 "big.off:2: the header declares 1000000000 vertices and 1 faces, more than the remaining");
  expect_invalid([] { read_mesh(write_temp("faces.off", "OFF\n3 100000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")); },
                 "the header declares 3 vertices and 100000 faces");
  expect_invalid([] { read_mesh(write_temp("index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")); },
                 "index.off:6: face 0 has vertex index 7, out of range for 3 vertices");
  // The smallest file that holds its counts is read.
  const MeshArrays m = read_mesh(write_temp("tight.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2"));
  EXPECT_EQ(m.face_vertices, (std::vector<int>{0, 1, 2}));
}

}  // namespace
}  // namespace dgpc::test
