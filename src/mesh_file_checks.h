// Internal to read_mesh: structural checks of OFF, PLY and OBJ files before OpenMesh reads them.
// OpenMesh's OFF and PLY readers trust the counts in a file (element counts, and the corner
// count of each face): a lying count makes them loop forever or allocate gigabytes. These
// checks walk the file once, bounding every count by the bytes that are really there, so that
// OpenMesh only ever sees a file whose structure is consistent.
#pragma once
#include <cstdint>
#include <string>

namespace gisym {

// Throws gisym::Error (Input) naming `path` unless the OFF file (ASCII, or OpenMesh's
// little-endian "OFF BINARY") is consistent: a header OpenMesh reads, vertex and face counts
// that match the lines (ASCII) or bytes (binary) that follow, nothing after the last face,
// finite coordinates (ASCII), every face's corners present and referring to existing vertices.
void check_off_file(const std::string& path, std::uintmax_t file_size);

// Throws gisym::Error (Input) naming `path` unless the PLY file (ASCII or binary) has a
// well-formed header whose element counts match the data: each ASCII element one line with
// exactly its properties' values, each binary list's count within the file, nothing after the
// last element, and finite vertex coordinates (ASCII).
void check_ply_file(const std::string& path, std::uintmax_t file_size);

// Throws gisym::Error (Input) naming `path` if a face of the OBJ file has a corner without a
// vertex index ("f /1 2 3"), on which OpenMesh's OBJ reader fails an assertion and aborts.
void check_obj_file(const std::string& path);

}  // namespace gisym
