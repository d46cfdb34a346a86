// libFuzzer target for gisym's whole read-and-validate path (read_mesh + validate_mesh), built
// and run by scripts/fuzz. An input is one format byte (its value modulo 5 picks .off, .ply,
// .obj, .stl or .xyz) followed by the file's bytes: OpenMesh reads files by name and extension, so the
// bytes go to a temporary file with that extension. A gisym::Error is the expected outcome of a
// bad file; a crash, a sanitizer report, a hang or a runaway allocation is a bug.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "gisym/error.h"
#include "gisym/read_mesh.h"
#include "gisym/validate_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  static const char* const extensions[] = {".off", ".ply", ".obj", ".stl", ".xyz"};
  if (size < 1) return 0;
  const std::string path = "/tmp/gisym-fuzz-" + std::to_string(getpid()) + extensions[data[0] % 5];
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) return 0;
  std::fwrite(data + 1, 1, size - 1, file);
  std::fclose(file);
  try {
    Eigen::MatrixXd V;
    Eigen::MatrixXi F;
    gisym::read_mesh(path, V, F);
    gisym::MeshInfo info;
    gisym::validate_mesh(path, V, F, info);
  } catch (const gisym::Error&) {
  }
  std::remove(path.c_str());
  return 0;
}
