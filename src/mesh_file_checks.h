// Internal to read_mesh: structural checks of OFF, PLY, OBJ and STL files before OpenMesh reads them.
// OpenMesh's OFF and PLY readers trust the counts in a file (element counts, and the corner
// count of each face): a lying count makes them loop forever or allocate gigabytes. These
// checks walk the file once, bounding every count by the bytes that are really there, so that
// OpenMesh only ever sees a file whose structure is consistent. OpenMesh's readers also hand
// every coordinate over as float, so the checks keep what they parse, in double precision.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gisym {

// What a check read of the file: the vertex coordinates in double precision (empty: OpenMesh's
// float ones stand, as for binary OFF whose coordinates are float), and for ASCII OFF and PLY,
// which OpenMesh misreads (comments, values beyond float range), the faces too (has_faces: then
// OpenMesh does not read the file).
struct ScannedMesh {
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<int>> faces;
  bool has_faces = false;
};

// Throws gisym::Error (Input) naming `path` unless the OFF file (ASCII, or OpenMesh's
// little-endian "OFF BINARY") is consistent: a header OpenMesh reads, vertex and face counts
// that match the lines (ASCII) or bytes (binary) that follow, nothing after the last face,
// finite coordinates (ASCII), every face's corners present and referring to existing vertices.
// '#' starts a comment, on a line of its own or after the values. ASCII: fills `scanned`
// (points and faces).
void check_off_file(const std::string& path, std::uintmax_t file_size, ScannedMesh& scanned);

// Throws gisym::Error (Input) naming `path` unless the PLY file (ASCII or binary) has a
// well-formed header whose element counts match the data: each ASCII element one line with
// exactly its properties' values, each binary list's count within the file, nothing after the
// last element, and finite vertex coordinates. Fills `scanned.points` from the vertex element's
// x, y and z properties (of any type; left empty when one is missing), and for ASCII PLY with
// those, `scanned.faces` too.
void check_ply_file(const std::string& path, std::uintmax_t file_size, ScannedMesh& scanned);

// Throws gisym::Error (Input) naming `path` if a face of the OBJ file has a corner without a
// vertex index ("f /1 2 3"), on which OpenMesh's OBJ reader fails an assertion and aborts, or
// a vertex line ("v") lacks three finite coordinates. Fills `scanned.points`, one per "v" line
// (OpenMesh skips those beyond float range, but its faces count every "v" line).
void check_obj_file(const std::string& path, ScannedMesh& scanned);

// Throws gisym::Error (Input) naming `path` when the STL file is neither ASCII ("solid" first,
// no NUL byte in its first 512) nor binary of exactly 84 + 50 bytes per triangle of its header's
// count (on which OpenMesh would read it as ASCII and find nothing).
void check_stl_file(const std::string& path, std::uintmax_t file_size);

}  // namespace gisym
