// libFuzzer target: the OFF reader (dgpc::read_mesh on a .off file), then Mesh.
// Anything but a result or dgpc::InvalidInput (a crash, a sanitizer report, an
// other exception, a hang, an allocation past -rss_limit_mb) is a finding.
#include "mesh_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return dgpc::fuzz::read_and_build(data, size, "off");
}
