#include "mesh_file_checks.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string_view>
#include <vector>

#include "gisym/error.h"
#include "gisym/parallel.h"

namespace gisym {
namespace {

// A token from a file, safe to print in a one-line message: printable ASCII, at most 24 chars.
std::string shown(std::string_view token) {
  std::string out;
  for (const char c : token.substr(0, 24)) out += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  return token.size() > 24 ? out + "..." : out;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

bool whole_integer(std::string_view t, long long& value) {
  if (t.empty() || t.size() > 20) return false;
  const std::string s(t);
  char* end = nullptr;
  errno = 0;
  value = std::strtoll(s.c_str(), &end, 10);
  return errno == 0 && end == s.c_str() + s.size();
}

// True if `t` is a number; `value` may then be NaN or infinite (also on overflow).
bool whole_real(std::string_view t, double& value) {
  if (t.empty() || t.size() > 64) return false;
  const std::string s(t);
  char* end = nullptr;
  value = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// Lines of a text file after its header, numbered from 1 as an editor would; with `comments`,
// '#' and what follows it on its line are no data.
class Lines {
 public:
  explicit Lines(std::ifstream& in, bool comments = false) : in_(in), comments_(comments) {}
  // The next line with a token, or false at the end of the file.
  bool next(std::vector<std::string_view>& tokens) {
    while (std::getline(in_, line_)) {
      stop_point();
      ++number_;
      if (comments_) line_.erase(std::min(line_.find('#'), line_.size()));
      tokens = split(line_);
      if (!tokens.empty()) return true;
    }
    return false;
  }
  long long number() const { return number_; }
  void skip_header(long long lines) { number_ = lines; }

 private:
  std::ifstream& in_;
  const bool comments_;
  std::string line_;
  long long number_ = 0;
};

// The first three of a vertex line's `count` values (OFF, OBJ): numbers, and finite; `expected`
// values at least.
std::array<double, 3> read_vertex(const std::string& path, long long index, const std::string_view* values,
                                  size_t count, size_t expected, long long line) {
  if (count < expected)
    throw input_error(path, "line " + std::to_string(line) + ": vertex " + std::to_string(index) + " has " +
                                std::to_string(count) + " values, expected " + std::to_string(expected));
  std::array<double, 3> p{};
  for (size_t c = 0; c < 3; ++c) {
    if (!whole_real(values[c], p[c]))
      throw input_error(path, "line " + std::to_string(line) + ": '" + shown(values[c]) + "' is not a coordinate");
    if (!std::isfinite(p[c])) throw input_error(path, "vertex " + std::to_string(index) + " has a NaN or infinite coordinate");
  }
  return p;
}

std::string too_big(const char* format, long long vertices, long long faces) {
  return std::string(format) + " header claims " + std::to_string(vertices) + " vertices and " + std::to_string(faces) +
         " faces, more than the file can hold";
}

void check_binary_off(const std::string& path, std::ifstream& in, std::uintmax_t file_size) {
  // OpenMesh reads binary OFF as little-endian 32-bit words: counts, float coordinates, and per
  // face a corner count and the corner indices.
  std::uintmax_t left = file_size - static_cast<std::uintmax_t>(in.tellg());
  auto word = [&]() {
    unsigned char b[4];
    in.read(reinterpret_cast<char*>(b), 4);
    left -= 4;
    return static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
           static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
  };
  if (left < 12) throw input_error(path, "truncated binary OFF header (no vertex and face counts)");
  const std::uint32_t nv = word(), nf = word();
  word();  // edge count, unused
  if (nv > left / 12 || nf > (left - 12ull * nv) / 4) throw input_error(path, too_big("binary OFF", nv, nf));
  in.seekg(12ll * nv, std::ios::cur);
  left -= 12ull * nv;
  for (std::uint32_t f = 0; f < nf; ++f) {
    stop_point();
    if (left < 4) throw input_error(path, "truncated binary OFF: " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    const std::uint32_t corners = word();
    if (corners > left / 4)
      throw input_error(path, "binary OFF: the file ends inside face " + std::to_string(f) + " (truncated, or its corner count " +
                                  std::to_string(corners) + " is wrong)");
    for (std::uint32_t c = 0; c < corners; ++c) {
      const std::uint32_t v = word();
      if (v >= nv)
        throw input_error(path, "face " + std::to_string(f) + " refers to vertex " + std::to_string(v) + ", which does not exist");
    }
  }
  if (left > 0) throw input_error(path, std::to_string(left) + " bytes after the last face (a count in the header is too small?)");
}

}  // namespace

void check_off_file(const std::string& path, std::uintmax_t file_size, ScannedMesh& scanned) {
  std::ifstream in(path, std::ios::binary);
  Lines lines(in, true);
  std::vector<std::string_view> head;
  lines.next(head);
  // OpenMesh's header: [ST][C][N]OFF, optionally followed by BINARY; it reads nothing else there.
  std::string_view keyword = head.empty() ? std::string_view() : head[0];
  const bool texcoords = keyword.substr(0, 2) == "ST";
  if (texcoords) keyword.remove_prefix(2);
  const bool colours = !keyword.empty() && keyword[0] == 'C';
  if (colours) keyword.remove_prefix(1);
  const bool normals = !keyword.empty() && keyword[0] == 'N';
  if (normals) keyword.remove_prefix(1);
  if (keyword != "OFF") throw input_error(path, "not an OFF file (its first line that is not a comment is not an OFF header)");
  if (head.size() > 1 && head[1] == "BINARY") {
    if (texcoords || colours || normals)
      throw input_error(path, "binary OFF with colours, normals or texture coordinates is not supported");
    if (head.size() > 2) throw input_error(path, "malformed binary OFF header");
    if (lines.number() != 1) throw input_error(path, "binary OFF: the header must be the first line, not a comment");
    return check_binary_off(path, in, file_size);
  }
  if (head.size() > 1)
    throw input_error(path, "the vertex and face counts must be on the line after '" + shown(head[0]) + "'");

  // ASCII: read here, in double precision (OpenMesh's reader reads float and knows no comments).
  std::vector<std::string_view> t;
  if (!lines.next(t)) throw input_error(path, "truncated OFF header (no vertex and face counts)");
  long long nv = 0, nf = 0, ne = 0;
  if (t.size() < 2 || t.size() > 3 || !whole_integer(t[0], nv) || !whole_integer(t[1], nf) ||
      (t.size() == 3 && !whole_integer(t[2], ne)))
    throw input_error(path, "malformed OFF header (expected vertex, face and edge counts, got '" + shown(t[0]) + "')");
  if (nv < 0 || nf < 0) throw input_error(path, "OFF header has negative counts");
  // Every ASCII vertex takes at least 6 bytes ("0 0 0\n"), every face at least 8 ("3 0 1 2\n").
  if (static_cast<std::uintmax_t>(nv) > file_size / 6 || static_cast<std::uintmax_t>(nf) > file_size / 8)
    throw input_error(path, too_big("OFF", nv, nf));

  const size_t vertex_values = normals ? 6 : 3;
  scanned.points.resize(static_cast<size_t>(nv));
  for (long long v = 0; v < nv; ++v) {
    if (!lines.next(t))
      throw input_error(path, "truncated: " + std::to_string(v) + " of the header's " + std::to_string(nv) + " vertices");
    scanned.points[static_cast<size_t>(v)] = read_vertex(path, v, t.data(), t.size(), vertex_values, lines.number());
  }
  scanned.faces.resize(static_cast<size_t>(nf));
  scanned.has_faces = true;
  for (long long f = 0; f < nf; ++f) {
    if (!lines.next(t))
      throw input_error(path, "truncated: " + std::to_string(f) + " of the header's " + std::to_string(nf) + " faces");
    long long corners = 0;
    if (!whole_integer(t[0], corners) || corners < 0 || static_cast<size_t>(corners) > t.size() - 1)
      throw input_error(path, "line " + std::to_string(lines.number()) + ": face " + std::to_string(f) + " announces '" +
                                  shown(t[0]) + "' corners but lists " + std::to_string(t.size() - 1) + " values");
    // Face colours belong to a COFF header; elsewhere values after the corners are a mistake.
    if (!colours && static_cast<size_t>(corners) + 1 < t.size())
      throw input_error(path, "line " + std::to_string(lines.number()) + ": face " + std::to_string(f) +
                                  " has values after its corners (face colours need a COFF header)");
    std::vector<int>& face = scanned.faces[static_cast<size_t>(f)];
    for (long long c = 1; c <= corners; ++c) {
      long long v = 0;
      if (!whole_integer(t[static_cast<size_t>(c)], v))
        throw input_error(path, "line " + std::to_string(lines.number()) + ": '" + shown(t[static_cast<size_t>(c)]) +
                                    "' is not a vertex index");
      if (v < 0 || v >= nv)
        throw input_error(path, "face " + std::to_string(f) + " refers to vertex " + std::to_string(v) + ", which does not exist");
      face.push_back(static_cast<int>(v));
    }
  }
  if (lines.next(t))
    throw input_error(path, "line " + std::to_string(lines.number()) + ": data after the header's " + std::to_string(nv) +
                                " vertices and " + std::to_string(nf) + " faces (a count is too small?)");
}

namespace {

// A PLY scalar type: its size in bytes (0: unknown), signedness and kind.
struct PlyType {
  int size = 0;
  bool is_signed = false, is_float = false;
};

struct PlyProperty {
  std::string name;
  PlyType value;  // of the value, or of each list item
  PlyType count;  // of a list's count; size 0: not a list
  int axis = -1;  // 0, 1, 2 for x, y, z
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};

PlyType ply_type(std::string_view type) {
  static const struct {
    const char* name;
    PlyType type;
  } types[] = {{"char", {1, true, false}},    {"int8", {1, true, false}},     {"uchar", {1, false, false}},
               {"uint8", {1, false, false}},  {"short", {2, true, false}},    {"int16", {2, true, false}},
               {"ushort", {2, false, false}}, {"uint16", {2, false, false}},  {"int", {4, true, false}},
               {"int32", {4, true, false}},   {"uint", {4, false, false}},    {"uint32", {4, false, false}},
               {"float", {4, true, true}},    {"float32", {4, true, true}},   {"double", {8, true, true}},
               {"float64", {8, true, true}}};
  for (const auto& t : types)
    if (type == t.name) return t.type;
  return {};
}

// The value of type `t` stored at `b` in a binary PLY body.
double ply_binary_value(const unsigned char* b, const PlyType& t, bool big_endian) {
  std::uint64_t raw = 0;
  for (int i = 0; i < t.size; ++i) raw |= static_cast<std::uint64_t>(b[big_endian ? t.size - 1 - i : i]) << (8 * i);
  if (t.is_float && t.size == 4) {
    float f;
    const std::uint32_t bits = static_cast<std::uint32_t>(raw);
    std::memcpy(&f, &bits, 4);
    return f;
  }
  if (t.is_float) {
    double d;
    std::memcpy(&d, &raw, 8);
    return d;
  }
  if (t.is_signed && (raw >> (8 * t.size - 1)) & 1u) return static_cast<double>(static_cast<long long>(raw) - (1ll << (8 * t.size)));
  return static_cast<double>(raw);
}

// A PLY header: its elements in order, the format, and how many lines it took.
struct PlyHeader {
  std::vector<PlyElement> elements;
  std::string format;
  long long lines = 0;
  int vertex_element = -1;  // the vertex element's index, when it has all of x, y and z
  const PlyElement* vertices() const {
    return vertex_element >= 0 ? &elements[static_cast<size_t>(vertex_element)] : nullptr;
  }
};

PlyHeader read_ply_header(const std::string& path, std::ifstream& in) {
  PlyHeader header;
  std::vector<PlyElement>& elements = header.elements;
  std::string& format = header.format;
  long long& header_lines = header.lines;
  std::string line;
  auto header_error = [&](const std::string& problem) {
    return input_error(path, "PLY header line " + std::to_string(header_lines) + ": " + problem);
  };
  for (;;) {
    if (!std::getline(in, line)) throw input_error(path, "truncated PLY header (no end_header)");
    ++header_lines;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::vector<std::string_view> t = split(line);
    if (header_lines == 1) {
      if (t.size() != 1 || t[0] != "ply") throw input_error(path, "not a PLY file (the first line is not 'ply')");
      continue;
    }
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "end_header") {
      if (t.size() != 1) throw header_error("malformed end_header line");
      break;
    }
    if (t[0] == "format") {
      if (t.size() != 3 || t[2] != "1.0" || (t[1] != "ascii" && t[1] != "binary_little_endian" && t[1] != "binary_big_endian"))
        throw header_error("unknown format '" + shown(line) + "'");
      format = std::string(t[1]);
    } else if (t[0] == "element") {
      long long count = 0;
      if (t.size() != 3 || !whole_integer(t[2], count)) throw header_error("malformed element line '" + shown(line) + "'");
      if (count < 0) throw header_error("element '" + shown(t[1]) + "' has a negative count");
      elements.push_back({std::string(t[1]), count, {}});
    } else if (t[0] == "property") {
      if (elements.empty()) throw header_error("property before any element");
      PlyProperty p;
      if (t.size() == 5 && t[1] == "list") {
        p.count = ply_type(t[2]);
        p.value = ply_type(t[3]);
        if (p.count.size == 0 || p.count.is_float || p.value.size == 0)
          throw header_error("unknown list type in '" + shown(line) + "'");
        p.name = std::string(t[4]);
      } else if (t.size() == 3) {
        // OpenMesh also accepts "property NAME TYPE".
        const bool name_first = ply_type(t[1]).size == 0;
        p.value = ply_type(t[name_first ? 2 : 1]);
        if (p.value.size == 0) throw header_error("unknown property type in '" + shown(line) + "'");
        p.name = std::string(t[name_first ? 1 : 2]);
        if (p.name.size() == 1 && p.name[0] >= 'x' && p.name[0] <= 'z') p.axis = p.name[0] - 'x';
      } else {
        throw header_error("malformed property line '" + shown(line) + "'");
      }
      elements.back().properties.push_back(p);
    } else {
      throw header_error("unknown keyword '" + shown(t[0]) + "'");
    }
  }
  if (format.empty()) throw input_error(path, "PLY header has no format line");
  // The vertex element's coordinates, kept when it has all of x, y and z (OpenMesh's vertices).
  for (size_t k = 0; k < elements.size() && header.vertex_element < 0; ++k)
    if (elements[k].name == "vertex") {
      int axes = 0;
      for (const PlyProperty& p : elements[k].properties) axes |= p.axis >= 0 ? 1 << p.axis : 0;
      if (axes == 7) header.vertex_element = static_cast<int>(k);
    }
  return header;
}

// Keeps value x of property p of instance k of element e, when it is a vertex coordinate.
void keep_coordinate(const std::string& path, const PlyHeader& header, const PlyElement& e, const PlyProperty& p,
                     long long k, double x, ScannedMesh& scanned) {
  if (&e != header.vertices() || p.axis < 0) return;
  if (!std::isfinite(x)) throw input_error(path, "vertex " + std::to_string(k) + " has a NaN or infinite coordinate");
  scanned.points[static_cast<size_t>(k)][static_cast<size_t>(p.axis)] = x;
}

// OpenMesh finds binary data 12 bytes ("\nend_header\n", 14 with \r\n) after the end of the
// header's last token: anything else between them would shift every value it reads.
void check_binary_ply_header_end(const std::string& path, std::ifstream& in, std::streamoff body_start) {
  std::string tail(14, '\0');
  const std::streamoff from = std::max<std::streamoff>(0, body_start - 14);
  in.seekg(from);
  in.read(&tail[0], body_start - from);
  tail.resize(static_cast<size_t>(body_start - from));
  auto ends = [&](const std::string& e) { return tail.size() > e.size() && tail.compare(tail.size() - e.size(), e.size(), e) == 0 &&
                                          !std::isspace(static_cast<unsigned char>(tail[tail.size() - e.size() - 1])); };
  if (!ends("\nend_header\n") && !ends("\r\nend_header\r\n"))
    throw input_error(path, "binary PLY header must end with a line 'end_header' right after its last line's last word");
  in.seekg(body_start);
}

// An ASCII body: one line per element instance, holding exactly its properties' values. The
// faces are read here too (OpenMesh's ASCII reader loses its place at a value beyond float
// range): the corner lists OpenMesh reads, the face element's vertex_indices or vertex_index.
void check_ascii_ply_body(const std::string& path, std::ifstream& in, const PlyHeader& header, std::uintmax_t body,
                          ScannedMesh& scanned) {
  const std::vector<PlyElement>& elements = header.elements;
  const PlyElement* vertices = header.vertices();
  const long long header_lines = header.lines;
  const PlyProperty* corners = nullptr;
  for (const PlyElement& e : elements)
    for (const PlyProperty& p : e.properties)
      if (e.name == "face" && p.count.size > 0 && (p.name == "vertex_indices" || p.name == "vertex_index") && !corners)
        corners = &p;
  scanned.has_faces = vertices != nullptr;
  Lines lines(in);
  lines.skip_header(header_lines);
  std::vector<std::string_view> t;
  for (const PlyElement& e : elements) {
    if (static_cast<std::uintmax_t>(e.count) > body / 2)  // a line takes at least 2 bytes ("0\n")
      throw input_error(path, "PLY header claims " + std::to_string(e.count) + " " + shown(e.name) +
                                  " elements, more than the file can hold");
    if (&e == vertices) scanned.points.resize(static_cast<size_t>(e.count));
    for (long long k = 0; k < e.count; ++k) {
      if (!lines.next(t))
        throw input_error(path, "truncated: " + std::to_string(k) + " of the header's " + std::to_string(e.count) + " " +
                                    shown(e.name) + " elements");
      size_t at = 0;
      for (const PlyProperty& p : e.properties) {
        long long n = 1;
        if (p.count.size > 0) {
          if (at >= t.size() || !whole_integer(t[at], n) || n < 0 || static_cast<size_t>(n) > t.size() - at - 1)
            throw input_error(path, "line " + std::to_string(lines.number()) + ": list '" + shown(p.name) +
                                        "' announces more values than the line holds");
          ++at;
        }
        if (&p == corners) scanned.faces.emplace_back();
        for (long long i = 0; i < n; ++i, ++at) {
          double x = 0;
          if (at >= t.size() || !whole_real(t[at], x))
            throw input_error(path, "line " + std::to_string(lines.number()) + ": too few or malformed values for " +
                                        shown(e.name) + " " + std::to_string(k));
          if (p.count.size == 0) keep_coordinate(path, header, e, p, k, x, scanned);
          if (&p != corners) continue;
          if (!(x == std::floor(x) && std::fabs(x) < 2e9))
            throw input_error(path, "line " + std::to_string(lines.number()) + ": '" + shown(t[at]) + "' is not a vertex index");
          scanned.faces.back().push_back(static_cast<int>(x));
        }
      }
      if (at != t.size())
        throw input_error(path, "line " + std::to_string(lines.number()) + ": more values than the properties of " +
                                    shown(e.name) + " " + std::to_string(k));
    }
  }
  if (lines.next(t))
    throw input_error(path, "line " + std::to_string(lines.number()) + ": data after the last element (a count is too small?)");
}

// A binary body: every element walked, reading only list counts and vertex coordinates.
void check_binary_ply_body(const std::string& path, std::ifstream& in, const PlyHeader& header, std::uintmax_t body,
                           ScannedMesh& scanned) {
  const std::vector<PlyElement>& elements = header.elements;
  const PlyElement* vertices = header.vertices();
  const bool big_endian = header.format == "binary_big_endian";
  std::uintmax_t left = body;
  auto consume = [&](std::uintmax_t bytes, const PlyElement& e, long long k) {
    if (bytes > left) throw input_error(path, "truncated: the file ends inside " + shown(e.name) + " " + std::to_string(k));
    left -= bytes;
  };
  for (const PlyElement& e : elements) {
    std::uintmax_t fixed = 0;
    for (const PlyProperty& p : e.properties) fixed += static_cast<std::uintmax_t>(p.count.size > 0 ? p.count.size : p.value.size);
    if (fixed == 0 && e.count > 0) throw input_error(path, "PLY element '" + shown(e.name) + "' has no properties");
    if (fixed > 0 && static_cast<std::uintmax_t>(e.count) > left / fixed)
      throw input_error(path, "PLY header claims " + std::to_string(e.count) + " " + shown(e.name) +
                                  " elements, more than the file can hold");
    if (&e == vertices) scanned.points.resize(static_cast<size_t>(e.count));
    unsigned char b[8];
    for (long long k = 0; k < e.count; ++k, stop_point())
      for (const PlyProperty& p : e.properties) {
        if (p.count.size == 0) {
          consume(static_cast<std::uintmax_t>(p.value.size), e, k);
          if (&e == vertices && p.axis >= 0) {
            in.read(reinterpret_cast<char*>(b), p.value.size);
            keep_coordinate(path, header, e, p, k, ply_binary_value(b, p.value, big_endian), scanned);
          } else {
            in.ignore(p.value.size);  // through the stream's buffer (a seek per value refills it: many times slower)
          }
          continue;
        }
        consume(static_cast<std::uintmax_t>(p.count.size), e, k);
        in.read(reinterpret_cast<char*>(b), p.count.size);
        const long long n = static_cast<long long>(ply_binary_value(b, p.count, big_endian));
        if (n < 0 || static_cast<std::uintmax_t>(n) > left / static_cast<std::uintmax_t>(p.value.size))
          throw input_error(path, shown(e.name) + " " + std::to_string(k) + ": list '" + shown(p.name) + "' claims " +
                                      std::to_string(n) + " values, more than the file holds");
        consume(static_cast<std::uintmax_t>(n) * static_cast<std::uintmax_t>(p.value.size), e, k);
        in.ignore(static_cast<std::streamsize>(n) * p.value.size);
      }
  }
  if (!in) throw input_error(path, "unreadable PLY data");
  // Tolerate trailing line breaks some writers append; anything else means a count is too small.
  const std::uintmax_t trailing = left;
  char c = 0;
  while (left > 0 && in.get(c)) {
    --left;
    if (!std::isspace(static_cast<unsigned char>(c)))
      throw input_error(path, std::to_string(trailing) + " bytes after the last element (a count in the header is too small?)");
  }
}

}  // namespace

void check_ply_file(const std::string& path, std::uintmax_t file_size, ScannedMesh& scanned) {
  std::ifstream in(path, std::ios::binary);
  const PlyHeader header = read_ply_header(path, in);
  const std::streamoff body_start = in.tellg();
  const std::uintmax_t body = file_size - static_cast<std::uintmax_t>(body_start);
  if (header.format == "ascii") {
    check_ascii_ply_body(path, in, header, body, scanned);
  } else {
    check_binary_ply_header_end(path, in, body_start);
    check_binary_ply_body(path, in, header, body, scanned);
  }
}

void check_obj_file(const std::string& path, ScannedMesh& scanned) {
  std::ifstream in(path, std::ios::binary);
  Lines lines(in, true);
  std::vector<std::string_view> t;
  while (lines.next(t)) {
    if (t[0] == "v") {
      const long long index = static_cast<long long>(scanned.points.size());
      scanned.points.push_back(read_vertex(path, index, t.data() + 1, t.size() - 1, 3, lines.number()));
    }
    if (t[0] != "f") continue;
    for (size_t c = 1; c < t.size(); ++c)
      if (t[c][0] == '/')
        throw input_error(path, "line " + std::to_string(lines.number()) + ": face corner '" + shown(t[c]) +
                                    "' has no vertex index");
  }
}

void check_stl_file(const std::string& path, std::uintmax_t file_size) {
  std::ifstream in(path, std::ios::binary);
  std::string head(static_cast<size_t>(std::min<std::uintmax_t>(file_size, 512)), '\0');
  in.read(&head[0], static_cast<std::streamsize>(head.size()));
  // OpenMesh reads a file as binary STL exactly when its size is 84 + 50 * (the header's count),
  // else as ASCII; a binary header may begin with "solid" too, but no ASCII file holds a NUL.
  std::uint32_t count = 0;
  if (file_size >= 84) {
    in.seekg(80);
    unsigned char b[4];
    in.read(reinterpret_cast<char*>(b), 4);
    count = static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
            static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
    if (file_size == 84 + 50ull * count) return;
  }
  const size_t start = head.find_first_not_of(" \t\r\n");
  const bool ascii = start != std::string::npos && head.compare(start, 5, "solid") == 0 && head.find('\0') == std::string::npos;
  if (ascii) return;
  if (file_size < 84)
    throw input_error(path, "truncated binary STL: " + std::to_string(file_size) + " bytes, less than its 84-byte header");
  throw input_error(path, "binary STL header counts " + std::to_string(count) + " triangles (84 + 50 x " +
                              std::to_string(count) + " = " + std::to_string(84 + 50ull * count) + " bytes), but the file has " +
                              std::to_string(file_size) + " bytes");
}

}  // namespace gisym
