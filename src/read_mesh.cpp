#include "gisym/read_mesh.h"

#include <OpenMesh/Core/IO/MeshIO.hh>  // registers the OFF, PLY, OBJ, STL readers
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <vector>

#include "gisym/error.h"
#include "mesh_file_checks.h"

namespace gisym {
namespace {

using namespace OpenMesh;

// OpenMesh's readers feed an importer. This one records the file's vertices and faces exactly as
// they come (a face soup), so that vertex order is the file's and faces OpenMesh's own mesh would
// reject as non-manifold are kept: the Laplacians need only triangles.
class SoupImporter : public IO::BaseImporter {
 public:
  std::vector<Vec3d> points;
  std::vector<std::vector<int>> faces;
  int invalid_faces = 0;

  VertexHandle add_vertex(const Vec3f& p) override { return add_vertex(Vec3d(p)); }
  VertexHandle add_vertex(const Vec3d& p) override {
    points.push_back(p);
    return VertexHandle(static_cast<int>(points.size()) - 1);
  }
  VertexHandle add_vertex() override { return add_vertex(Vec3d(0, 0, 0)); }
  FaceHandle add_face(const VHandles& idx) override {
    std::vector<int> face;
    for (const auto& v : idx) {
      if (v.idx() < 0 || v.idx() >= static_cast<int>(points.size())) {
        ++invalid_faces;
        return FaceHandle();
      }
      face.push_back(v.idx());
    }
    faces.push_back(std::move(face));
    return FaceHandle(static_cast<int>(faces.size()) - 1);
  }
  void set_point(VertexHandle v, const Vec3f& p) override {
    if (v.idx() >= 0 && v.idx() < static_cast<int>(points.size())) points[v.idx()] = Vec3d(p);
  }
  size_t n_vertices() const override { return points.size(); }
  size_t n_faces() const override { return faces.size(); }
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

}  // namespace

void read_mesh(const std::string& path, Eigen::MatrixXd& V, Eigen::MatrixXi& F, ReadInfo* info) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw input_error(path, "no such file");
  if (fs::is_directory(path, ec)) throw input_error(path, "is a directory, not a mesh file");
  if (!fs::is_regular_file(path, ec)) throw input_error(path, "not a regular file");
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".off" && ext != ".ply" && ext != ".obj" && ext != ".stl")
    throw input_error(path, "unknown mesh format '" + ext + "' (expected .off, .ply, .obj or .stl)");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (size == 0) throw input_error(path, "empty file");
  if (ext == ".off") check_off_file(path, size);
  if (ext == ".ply") check_ply_file(path, size);
  if (ext == ".obj") check_obj_file(path);

  SoupImporter soup;
  bool ok;
  {
    SilenceOpenMesh quiet;
    IO::Options options;
    ok = IO::IOManager().read(path, soup, options);
  }
  if (!ok) throw input_error(path, "not a readable " + ext.substr(1) + " mesh (truncated or malformed)");
  if (soup.invalid_faces > 0)
    throw input_error(path, std::to_string(soup.invalid_faces) + " face(s) refer to vertices that do not exist");
  if (soup.points.empty()) throw input_error(path, "no vertices");

  ReadInfo read;
  int triangles = 0;
  for (const auto& f : soup.faces) {
    if (f.size() < 3) {
      ++read.rejected_faces;
      continue;
    }
    if (f.size() > 3) ++read.polygon_faces;
    triangles += static_cast<int>(f.size()) - 2;
  }
  V.resize(static_cast<Eigen::Index>(soup.points.size()), 3);
  for (size_t i = 0; i < soup.points.size(); ++i)
    for (int c = 0; c < 3; ++c) V(static_cast<Eigen::Index>(i), c) = soup.points[i][c];
  F.resize(triangles, 3);
  int t = 0;
  for (const auto& f : soup.faces)
    for (size_t k = 2; k < f.size(); ++k) F.row(t++) << f[0], f[k - 1], f[k];  // fan triangulation
  if (info) *info = read;
}

}  // namespace gisym
