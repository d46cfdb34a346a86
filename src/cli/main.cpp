// gisym's command line: a thin layer over the library (see docs/formats.md for the formats and exit codes).
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <stdexcept>
#include <new>
#include <string>
#include <vector>

#include "gisym/detector.h"
#include "gisym/error.h"
#include "gisym/evaluation.h"
#include "gisym/options.h"
#include "gisym/read_mesh.h"
#include "gisym/report.h"

namespace {

constexpr int kExitOk = 0, kExitUsage = 2, kExitInput = 3, kExitComputation = 4;

struct UsageError {
  std::string message;
};

// all: every detect option, not only the common ones.
void print_help(bool all) {
  std::cout << "gisym " << GISYM_VERSION << ": global intrinsic symmetries of a surface mesh\n\n"
            << "usage: gisym detect MESH [-o DIR] [options]\n"
            << "       gisym detect MESH MESH... | --list FILE [-o DIR] [options]   (batch)\n"
            << "       gisym eval MESH MAP... --truth PAIRS [--surface SURFACE] [--max-pairs N] [--json]\n"
            << "       gisym --help | --help-all | --version\n\n"
            << "detect: finds the intrinsic symmetries of MESH (OFF, PLY, OBJ, STL) and writes, into DIR\n"
            << "(default: <mesh stem>.gisym/ in the current directory), symmetry-<k>.txt (k = 0 the best;\n"
            << "line i = the image of vertex i) and report.json. Batch mode (several meshes, or --list FILE\n"
            << "with one path a line): each mesh gets <stem>.gisym/, or DIR/<stem>/ with -o DIR; a failing mesh\n"
            << "does not stop the others; one status line per mesh; the exit status is the worst one.\n\n"
            << "eval: geodesic error of each MAP (a symmetry-<k>.txt, or a directory: each of its maps) against\n"
            << "the ground-truth pairs 'i j' of PAIRS, in units of sqrt(area): mean, median, shares of pairs\n"
            << "within 0.025, 0.05, 0.10, 0.25, and the same for the identity map. --max-pairs N: at most N\n"
            << "pairs, evenly strided (0: all) [" << gisym::kDefaultMaxPairs << "]; --json: print JSON instead;\n"
            << "--surface SURFACE: MESH is a point cloud sampled from the mesh SURFACE; geodesics on SURFACE,\n"
            << "each point standing for its nearest vertex.\n\n"
            << (all ? "detect options, all of them (default in brackets):\n"
                    : "common detect options (default in brackets; gisym --help-all lists every option):\n");
  const gisym::DetectOptions defaults;
  for (const auto& spec : gisym::detect_option_specs()) {
    if (!all && !spec.common) continue;
    std::string head = "  --" + spec.name + (spec.value_name.empty() ? "" : " " + spec.value_name);
    if (head.size() < 32) head.resize(32, ' ');
    std::cout << head << " " << spec.help << " [" << spec.get(defaults) << "]\n";
  }
  std::cout << "  -o, --output DIR                output directory [<mesh stem>.gisym]\n"
            << "  --list FILE                     also process the meshes listed in FILE (batch mode)\n"
            << "  --quiet                         no progress on stderr, no summary on stdout\n\n"
            << "exit status: 0 success (also when no symmetry is found), 2 usage error,\n"
            << "3 unreadable or invalid input, 4 the computation failed (also: over --max-memory);\n"
            << "batch mode: the worst status of its meshes\n";
}

// Prints the one-line error of the exception `failure` and returns its exit status.
int report_failure(const std::exception_ptr& failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const UsageError& e) {
    std::cerr << "gisym: error: " << e.message << "\n";
    return kExitUsage;
  } catch (const gisym::Error& e) {
    std::cerr << "gisym: error: " << e.what() << "\n";
    return e.kind() == gisym::ErrorKind::Input ? kExitInput : kExitComputation;
  } catch (const std::bad_alloc&) {
    std::cerr << "gisym: error: out of memory\n";
    return kExitComputation;
  } catch (const std::exception& e) {
    std::cerr << "gisym: error: " << e.what() << "\n";
    return kExitComputation;
  }
}

// The meshes of a --list file: one path a line; blank lines and lines starting with # skipped.
std::vector<std::string> read_list(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw gisym::input_error(file, "cannot read the mesh list");
  std::vector<std::string> meshes;
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    const size_t start = line.find_first_not_of(" \t");
    if (start != std::string::npos && line[start] != '#') meshes.push_back(line.substr(start));
  }
  if (meshes.empty()) throw UsageError{"the list " + file + " names no mesh"};
  return meshes;
}

// Runs one mesh and writes its outputs; returns the number of symmetries found.
size_t detect_one(const std::string& mesh, const std::string& out_dir, const gisym::DetectOptions& options, bool quiet) {
  gisym::check_output_dir(out_dir);
  gisym::Detector detector(options);
  if (!quiet) detector.set_progress([](const std::string& m) { std::cerr << "gisym: " << m << std::endl; });
  const gisym::DetectReport report = detector.run(mesh);
  // Left out without being asked (--stray-area): said even with --quiet.
  if (report.stray_components > 0) std::cerr << "gisym: note: " << mesh << ": " << gisym::largest_component_note(report, options) << std::endl;
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  if (options.colored) gisym::read_mesh(mesh, V, F);  // the PLY shows the mesh as read
  gisym::write_outputs(out_dir, report, options, V, F);
  if (!quiet) {
    if (report.point_cloud)
      std::cout << mesh << ": " << report.mesh.vertices << " points (" << report.used_vertices << " on its surface)";
    else
      std::cout << mesh << ": " << report.used_vertices << " vertices";
    std::cout << ", d = " << report.signature.size() << ", "
              << report.symmetries.size() << " symmetr" << (report.symmetries.size() == 1 ? "y" : "ies") << " found\n";
    for (size_t k = 0; k < report.symmetries.size(); ++k) {
      const auto& s = report.symmetries[k];
      std::printf("  symmetry-%zu  %s  score %.4f  fixed %.1f%%  T(T(v))=v %.1f%%\n", k,
                  gisym::to_string(s.signs).c_str(), s.score, 100 * s.fixed_share, 100 * s.involution_share);
    }
    const gisym::SymmetryGroup& group = report.detection.group;
    if (report.detection.group_searched && !group.elements.empty()) {
      std::cout << "  group " << group.name << ", order " << group.order();
      if (group.elements.size() > report.symmetries.size())
        std::cout << " (maps of " << report.symmetries.size() << " of its " << group.elements.size()
                  << " elements besides the identity written: --max-symmetries)";
      std::cout << "\n";
    }
    std::cout << "outputs in " << out_dir << "/" << std::endl;
  }
  return report.symmetries.size();
}

int detect(const std::vector<std::string>& args) {
  gisym::DetectOptions options;
  std::vector<std::string> meshes;
  std::string out_dir, list;
  bool quiet = false;
  for (size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a == "-o" || a == "--output" || a == "--list") {
      if (k + 1 >= args.size()) throw UsageError{a + (a == "--list" ? " needs a file" : " needs a directory")};
      (a == "--list" ? list : out_dir) = args[++k];
      continue;
    }
    if (a == "--quiet") {
      quiet = true;
      continue;
    }
    if (a.rfind("--", 0) == 0) {
      std::string name = a.substr(2), value;
      const size_t eq = name.find('=');
      const bool inline_value = eq != std::string::npos;
      if (inline_value) value = name.substr(eq + 1), name = name.substr(0, eq);
      const gisym::OptionSpec* spec = gisym::find_detect_option(name);
      if (!spec) throw UsageError{"unknown option --" + name + " (see gisym --help)"};
      if (!spec->value_name.empty() && !inline_value) {
        if (k + 1 >= args.size()) throw UsageError{"--" + name + " needs a value (" + spec->value_name + ")"};
        value = args[++k];
      }
      try {
        gisym::set_detect_option(options, name, value);
      } catch (const std::invalid_argument& e) {
        throw UsageError{e.what()};
      }
      continue;
    }
    meshes.push_back(a);
  }
  try {
    gisym::check_option_bounds(options);
  } catch (const std::invalid_argument& e) {
    throw UsageError{e.what()};
  }
  if (!list.empty()) {
    const std::vector<std::string> listed = read_list(list);
    meshes.insert(meshes.end(), listed.begin(), listed.end());
  }
  if (meshes.empty()) throw UsageError{"detect needs a MESH (usage: gisym detect MESH [-o DIR] [options])"};
  namespace fs = std::filesystem;
  if (meshes.size() == 1 && list.empty()) {
    detect_one(meshes[0], out_dir.empty() ? fs::path(meshes[0]).stem().string() + ".gisym" : out_dir, options, quiet);
    return kExitOk;
  }

  // Batch: every mesh gets its own directory, <stem>.gisym or DIR/<stem> (-2, -3, ... appended
  // to a stem seen before); a failure is reported and the batch goes on; the worst status wins.
  std::set<std::string> used;
  int worst = kExitOk;
  size_t failed = 0;
  for (const std::string& mesh : meshes) {
    const std::string base = fs::path(mesh).stem().string();
    std::string stem = base;
    for (int n = 2; !used.insert(stem).second; ++n) stem = base + "-" + std::to_string(n);
    const std::string dir = out_dir.empty() ? stem + ".gisym" : (fs::path(out_dir) / stem).string();
    try {
      const size_t found = detect_one(mesh, dir, options, quiet);
      std::cout << "ok      " << mesh << " -> " << dir << "/ (" << found << " symmetr" << (found == 1 ? "y" : "ies") << ")"
                << std::endl;
    } catch (...) {
      const int status = report_failure(std::current_exception());
      std::cout << "failed  " << mesh << " (exit " << status << ")" << std::endl;
      worst = std::max(worst, status);
      ++failed;
    }
  }
  std::cout << meshes.size() - failed << " of " << meshes.size() << " meshes done, " << failed << " failed" << std::endl;
  return worst;
}

// The maps of `gisym eval`: MAP itself, or the symmetry-<k>.txt files of the directory MAP by k.
std::vector<std::string> map_files(const std::string& map) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(map)) return {map};
  std::vector<std::pair<long, std::string>> found;
  for (const auto& entry : fs::directory_iterator(map)) {
    const std::string name = entry.path().filename().string();
    const size_t digits = name.size() > 13 ? name.size() - 13 : 0;  // "symmetry-" + k + ".txt"
    if (digits && name.rfind("symmetry-", 0) == 0 && name.compare(name.size() - 4, 4, ".txt") == 0 &&
        name.find_first_not_of("0123456789", 9) == 9 + digits)
      found.emplace_back(std::stol(name.substr(9, digits)), entry.path().string());
  }
  if (found.empty()) throw gisym::input_error(map, "directory holds no symmetry-<k>.txt");
  std::sort(found.begin(), found.end());
  std::vector<std::string> files;
  for (const auto& f : found) files.push_back(f.second);
  return files;
}

int eval(const std::vector<std::string>& args) {
  const char* usage = "usage: gisym eval MESH MAP... --truth PAIRS [--surface SURFACE] [--max-pairs N] [--json]";
  std::vector<std::string> positional;
  std::string truth, surface;
  bool json = false;
  int max_pairs = gisym::kDefaultMaxPairs;
  for (size_t k = 0; k < args.size(); ++k) {
    if (args[k] == "--max-pairs") {
      if (k + 1 >= args.size()) throw UsageError{"--max-pairs needs a count (0: all)"};
      const std::string v = args[++k];
      if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos || v.size() > 9)
        throw UsageError{"--max-pairs: expected a count (0: all), got '" + v + "'"};
      max_pairs = std::stoi(v);
    } else if (args[k] == "--truth") {
      if (k + 1 >= args.size()) throw UsageError{"--truth needs a file of pairs"};
      truth = args[++k];
    } else if (args[k] == "--surface") {
      if (k + 1 >= args.size()) throw UsageError{"--surface needs a mesh file"};
      surface = args[++k];
    } else if (args[k] == "--json") {
      json = true;
    } else if (args[k].rfind("--", 0) == 0) {
      throw UsageError{"eval: unknown option " + args[k] + " (" + usage + ")"};
    } else {
      positional.push_back(args[k]);
    }
  }
  if (positional.size() < 2 || truth.empty()) throw UsageError{std::string("eval needs MESH, MAP and --truth (") + usage + ")"};
  std::vector<std::string> maps;
  for (size_t k = 1; k < positional.size(); ++k)
    for (const auto& file : map_files(positional[k])) maps.push_back(file);
  const gisym::Evaluation e = gisym::evaluate_maps(positional[0], maps, truth, max_pairs, surface);
  if (json) {
    std::cout << gisym::evaluation_json(e);
    return kExitOk;
  }
  std::printf("%s: %d vertices, %d component%s; %s: %d of %d pairs (%d distinct targets), %.1f s\n",
              e.mesh_path.c_str(), e.mesh.vertices, e.mesh.components, e.mesh.components == 1 ? "" : "s",
              e.truth_path.c_str(), e.pairs, e.truth_pairs, e.targets, e.seconds);
  std::printf("pair error = geodesic distance(predicted image, true image) / sqrt(area)\n");
  if (!e.cloud_path.empty())
    std::printf("the maps of the points of %s, each point by its nearest vertex\n", e.cloud_path.c_str());
  else if (e.point_cloud)
    std::printf("a point cloud: geodesics on the surface reconstructed over its points, as gisym detect makes it\n");
  if (e.geodesic_vertices > 0)
    std::printf("geodesics on a simplification to %d vertices: the heat method underflows on the mesh itself\n",
                e.geodesic_vertices);
  std::string head = "map";
  size_t width = 8;
  for (const auto& p : e.map_paths) width = std::max(width, p.size());
  head.resize(width, ' ');
  std::printf("%s     mean   median", head.c_str());
  for (const double t : gisym::error_thresholds()) std::printf("  <=%-5g", t);
  std::printf("\n");
  const auto row = [&](std::string name, const gisym::ErrorSummary& s) {
    name.resize(width, ' ');
    std::printf("%s  %7.4f  %7.4f", name.c_str(), s.mean, s.median);
    for (const double w : s.within) std::printf("  %6.1f%%", 100 * w);
    std::printf("\n");
  };
  for (size_t m = 0; m < e.maps.size(); ++m) row(e.map_paths[m], e.maps[m]);
  row("identity", e.identity);
  const auto infinite = [&](const std::string& name, const gisym::ErrorSummary& s) {
    if (s.infinite == 0) return;
    std::printf("%s: %d of %d pairs of infinite error (the image in another component than the true one)", name.c_str(),
                s.infinite, e.pairs);
    if (s.infinite < e.pairs) std::printf("; mean error of the other %d: %.4f", e.pairs - s.infinite, s.finite_mean);
    std::printf("\n");
  };
  for (size_t m = 0; m < e.maps.size(); ++m) infinite(e.map_paths[m], e.maps[m]);
  infinite("identity", e.identity);
  if (e.maps.size() > 1) {
    const bool any_infinite =
        std::any_of(e.maps.begin(), e.maps.end(), [](const gisym::ErrorSummary& s) { return s.infinite > 0; });
    std::printf("best (%s): %s\n",
                any_infinite ? "fewest pairs of infinite error, then lowest mean error of the others" : "lowest mean error",
                e.map_paths[static_cast<size_t>(e.best)].c_str());
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  gisym::install_interrupt_handlers();
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty()) throw UsageError{"no command (usage: gisym detect MESH [-o DIR] [options]; see gisym --help)"};
    // --help-all: every detect option; the other spellings: the common ones.
    const auto asks_help = [](const std::string& a) { return a == "--help" || a == "-h" || a == "--help-all"; };
    if (asks_help(args[0]) || args[0] == "help") {
      print_help(args[0] == "--help-all");
      return kExitOk;
    }
    if (args[0] == "--version") {
      std::cout << "gisym " << GISYM_VERSION << " (compiled for " << GISYM_ARCH << ")\n";
      return kExitOk;
    }
    if (args[0] == "detect" || args[0] == "eval") {
      const std::vector<std::string> rest(args.begin() + 1, args.end());
      for (const auto& a : rest)
        if (asks_help(a)) {
          print_help(a == "--help-all");
          return kExitOk;
        }
      return args[0] == "detect" ? detect(rest) : eval(rest);
    }
    throw UsageError{"unknown command '" + args[0] + "' (see gisym --help)"};
  } catch (...) {
    return report_failure(std::current_exception());
  }
}
