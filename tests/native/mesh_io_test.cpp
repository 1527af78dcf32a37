#include "dgpc/mesh_io.h"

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

}  // namespace
}  // namespace dgpc::test
