#include "gisym/read_mesh.h"

#include <OpenMesh/Core/IO/MeshIO.hh>  // registers the OFF, PLY, OBJ, STL readers
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include "gisym/error.h"
#include "gisym/parallel.h"
#include "mesh_file_checks.h"

namespace gisym {
namespace {

using namespace OpenMesh;

// OpenMesh's readers feed an importer. This one records the file's vertices and faces exactly as
// they come (a face soup), so that vertex order is the file's and faces OpenMesh's own mesh would
// reject as non-manifold are kept: the Laplacians need only triangles. Corner indices are checked
// once the vertices are final (read_mesh()). Each element asks for a stop (stop_point()).
class SoupImporter : public IO::BaseImporter {
 public:
  ScannedMesh soup;

  VertexHandle add_vertex(const Vec3f& p) override { return add_vertex(Vec3d(p)); }
  VertexHandle add_vertex(const Vec3d& p) override {
    stop_point();
    soup.points.push_back({p[0], p[1], p[2]});
    return VertexHandle(static_cast<int>(soup.points.size()) - 1);
  }
  VertexHandle add_vertex() override { return add_vertex(Vec3d(0, 0, 0)); }
  FaceHandle add_face(const VHandles& idx) override {
    stop_point();
    std::vector<int> face;
    for (const auto& v : idx) face.push_back(v.idx());
    soup.faces.push_back(std::move(face));
    return FaceHandle(static_cast<int>(soup.faces.size()) - 1);
  }
  void set_point(VertexHandle v, const Vec3f& p) override {
    if (v.idx() >= 0 && v.idx() < static_cast<int>(soup.points.size())) soup.points[v.idx()] = {p[0], p[1], p[2]};
  }
  size_t n_vertices() const override { return soup.points.size(); }
  size_t n_faces() const override { return soup.faces.size(); }
  size_t n_edges() const override { return 0; }

  // Attributes gisym does not use.
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
  FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec2f>&) override {}
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec3f>&) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_normal(VertexHandle, const Vec3f&) override {}
  void set_normal(VertexHandle, const Vec3d&) override {}
  void set_color(VertexHandle, const Vec3uc&) override {}
  void set_color(VertexHandle, const Vec4uc&) override {}
  void set_color(VertexHandle, const Vec3f&) override {}
  void set_color(VertexHandle, const Vec4f&) override {}
  void set_texcoord(VertexHandle, const Vec2f&) override {}
  void set_status(VertexHandle, const Attributes::StatusInfo&) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle, const Vec2f&) override {}
  void set_texcoord(VertexHandle, const Vec3f&) override {}
  void set_texcoord(HalfedgeHandle, const Vec3f&) override {}
  void set_status(HalfedgeHandle, const Attributes::StatusInfo&) override {}
  void set_color(EdgeHandle, const Vec3uc&) override {}
  void set_color(EdgeHandle, const Vec4uc&) override {}
  void set_color(EdgeHandle, const Vec3f&) override {}
  void set_color(EdgeHandle, const Vec4f&) override {}
  void set_status(EdgeHandle, const Attributes::StatusInfo&) override {}
  void set_normal(FaceHandle, const Vec3f&) override {}
  void set_normal(FaceHandle, const Vec3d&) override {}
  void set_color(FaceHandle, const Vec3uc&) override {}
  void set_color(FaceHandle, const Vec4uc&) override {}
  void set_color(FaceHandle, const Vec3f&) override {}
  void set_color(FaceHandle, const Vec4f&) override {}
  void set_status(FaceHandle, const Attributes::StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}
};

// OpenMesh reports problems on its own streams; gisym reports them itself, in one line. (Muted by
// disabling them: OpenMesh's disconnect() leaks the target that connect() allocated.)
class SilenceOpenMesh {
 public:
  SilenceOpenMesh() {
    for (int k = 0; k < 3; ++k) {
      was_enabled_[k] = streams_[k]->is_enabled();
      streams_[k]->disable();
    }
  }
  ~SilenceOpenMesh() {
    for (int k = 0; k < 3; ++k)
      if (was_enabled_[k]) streams_[k]->enable();
  }

 private:
  mostream* const streams_[3] = {&omerr(), &omlog(), &omout()};
  bool was_enabled_[3] = {};
};

// A text point file (.xyz, .pts): x y z first on each line, further columns (normals, colours,
// intensities) ignored; blank lines and '#' comments skipped, and a first line holding only the
// point count (as some .pts writers put it). Commas or semicolons may separate the values.
void read_point_file(const std::string& path, ScannedMesh& scanned) {
  std::ifstream in(path);
  if (!in) throw input_error(path, "cannot be opened");
  std::string line;
  long long line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const size_t comment = line.find('#');
    if (comment != std::string::npos) line.resize(comment);
    std::array<double, 3> p{};
    int read = 0;
    const char* at = line.c_str();
    for (; read < 3; ++read) {
      while (*at == ' ' || *at == '\t' || (read > 0 && (*at == ',' || *at == ';'))) ++at;  // CSV-like too
      char* end = nullptr;
      p[static_cast<size_t>(read)] = std::strtod(at, &end);
      if (end == at) break;
      at = end;
    }
    if (read == 0 && line.find_first_not_of(" \t\r,;") == std::string::npos) continue;
    if (read == 1 && line_number == 1) continue;  // the point count
    if (read < 3)
      throw input_error(path, "line " + std::to_string(line_number) + ": expected x y z, found '" + line.substr(0, 60) + "'");
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw input_error(path, "line " + std::to_string(line_number) + ": a coordinate is not finite");
    scanned.points.push_back(p);
    if ((scanned.points.size() & 0xffff) == 0) stop_point();
  }
  scanned.has_faces = true;  // none: a cloud
}

}  // namespace

void read_mesh(const std::string& path, Eigen::MatrixXd& V, Eigen::MatrixXi& F, ReadInfo* info) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw input_error(path, "no such file");
  if (fs::is_directory(path, ec)) throw input_error(path, "is a directory, not a mesh file");
  if (!fs::is_regular_file(path, ec)) throw input_error(path, "not a regular file");
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".off" && ext != ".ply" && ext != ".obj" && ext != ".stl" && ext != ".xyz" && ext != ".pts")
    throw input_error(path, "unknown mesh format '" + ext + "' (expected .off, .ply, .obj, .stl, or .xyz, .pts points)");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (size == 0) throw input_error(path, "empty file");
  // The checks read the coordinates in double precision (OpenMesh's readers give float), and
  // ASCII OFF whole.
  ScannedMesh mesh;
  if (ext == ".off") check_off_file(path, size, mesh);
  if (ext == ".ply") check_ply_file(path, size, mesh);
  if (ext == ".obj") check_obj_file(path, mesh);
  if (ext == ".stl") check_stl_file(path, size);
  if (ext == ".xyz" || ext == ".pts") read_point_file(path, mesh);
  if (!mesh.has_faces) {
    SoupImporter importer;
    bool ok;
    {
      SilenceOpenMesh quiet;
      IO::Options options;
      ok = IO::IOManager().read(path, importer, options);
    }
    if (!ok) throw input_error(path, "not a readable " + ext.substr(1) + " mesh (truncated or malformed)");
    // OpenMesh's OBJ reader skips a vertex beyond float range, yet numbers the faces' corners by
    // the file's vertex lines, which the check counted.
    if (mesh.points.empty()) mesh.points = std::move(importer.soup.points);
    else if (importer.soup.points.size() > mesh.points.size())
      throw input_error(path, "OpenMesh read " + std::to_string(importer.soup.points.size()) + " vertices, more than the " +
                                  std::to_string(mesh.points.size()) + " of the file");
    mesh.faces = std::move(importer.soup.faces);
  }
  const long long n = static_cast<long long>(mesh.points.size());
  const long long invalid_faces = std::count_if(mesh.faces.begin(), mesh.faces.end(), [&](const std::vector<int>& f) {
    return std::any_of(f.begin(), f.end(), [&](int v) { return v < 0 || v >= n; });
  });
  if (invalid_faces > 0)
    throw input_error(path, std::to_string(invalid_faces) + " face(s) refer to vertices that do not exist");
  if (mesh.points.empty()) throw input_error(path, "no vertices");

  ReadInfo read;
  int triangles = 0;
  for (const auto& f : mesh.faces) {
    if (f.size() < 3) {
      ++read.rejected_faces;
      continue;
    }
    if (f.size() > 3) ++read.polygon_faces;
    triangles += static_cast<int>(f.size()) - 2;
  }
  V.resize(static_cast<Eigen::Index>(mesh.points.size()), 3);
  for (size_t i = 0; i < mesh.points.size(); ++i)
    for (int c = 0; c < 3; ++c) V(static_cast<Eigen::Index>(i), c) = mesh.points[i][static_cast<size_t>(c)];
  F.resize(triangles, 3);
  int t = 0;
  for (const auto& f : mesh.faces)
    for (size_t k = 2; k < f.size(); ++k) F.row(t++) << f[0], f[k - 1], f[k];  // fan triangulation
  if (info) *info = read;
}

}  // namespace gisym
