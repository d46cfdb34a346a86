// gisym's command line: a thin layer over the library (see README.md for the formats and exit codes).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "gisym/detector.h"
#include "gisym/error.h"
#include "gisym/options.h"
#include "gisym/report.h"

namespace {

constexpr int kExitOk = 0, kExitUsage = 2, kExitInput = 3, kExitComputation = 4;

struct UsageError {
  std::string message;
};

void print_help() {
  std::cout << "gisym " << GISYM_VERSION << ": global intrinsic symmetries of a surface mesh\n\n"
            << "usage: gisym detect MESH [-o DIR] [options]\n"
            << "       gisym --help | --version\n\n"
            << "detect: finds the intrinsic symmetries of MESH (OFF, PLY, OBJ, STL) and writes, into DIR\n"
            << "(default: <mesh stem>.gisym/ in the current directory), symmetry-<k>.txt (k = 0 the best;\n"
            << "line i = the image of vertex i) and report.json.\n\noptions (default in brackets):\n";
  const gisym::DetectOptions defaults;
  for (const auto& spec : gisym::detect_option_specs()) {
    std::string head = "  --" + spec.name + (spec.value_name.empty() ? "" : " " + spec.value_name);
    if (head.size() < 32) head.resize(32, ' ');
    std::cout << head << " " << spec.help << " [" << spec.get(defaults) << "]\n";
  }
  std::cout << "  -o, --output DIR                output directory [<mesh stem>.gisym]\n"
            << "  --quiet                         no progress on stderr, no summary on stdout\n\n"
            << "exit status: 0 success (also when no symmetry is found), 2 usage error,\n"
            << "3 unreadable or invalid input, 4 the computation failed\n";
}

int detect(const std::vector<std::string>& args) {
  gisym::DetectOptions options;
  std::string mesh, out_dir;
  bool quiet = false;
  for (size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a == "-o" || a == "--output") {
      if (k + 1 >= args.size()) throw UsageError{a + " needs a directory"};
      out_dir = args[++k];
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
      const gisym::OptionSpec* spec = nullptr;
      for (const auto& s : gisym::detect_option_specs())
        if (s.name == name) spec = &s;
      if (!spec) throw UsageError{"unknown option --" + name + " (see gisym --help)"};
      if (!spec->value_name.empty() && !inline_value) {
        if (k + 1 >= args.size()) throw UsageError{"--" + name + " needs a value (" + spec->value_name + ")"};
        value = args[++k];
      }
      try {
        spec->set(options, value);
      } catch (const std::invalid_argument& e) {
        throw UsageError{"--" + name + ": " + e.what()};
      }
      continue;
    }
    if (!mesh.empty()) throw UsageError{"one mesh at a time: got '" + mesh + "' and '" + a + "'"};
    mesh = a;
  }
  if (mesh.empty()) throw UsageError{"detect needs a MESH (usage: gisym detect MESH [-o DIR] [options])"};
  if (out_dir.empty()) out_dir = std::filesystem::path(mesh).stem().string() + ".gisym";

  gisym::Detector detector(options);
  if (!quiet) detector.set_progress([](const std::string& m) { std::cerr << "gisym: " << m << std::endl; });
  const gisym::DetectReport report = detector.run(mesh);
  gisym::write_outputs(out_dir, report, options);
  if (!quiet) {
    std::cout << mesh << ": " << report.used_vertices << " vertices, d = " << report.signature.size() << ", "
              << report.symmetries.size() << " symmetr" << (report.symmetries.size() == 1 ? "y" : "ies") << " found\n";
    for (size_t k = 0; k < report.symmetries.size(); ++k) {
      const auto& s = report.symmetries[k];
      std::printf("  symmetry-%zu  %s  score %.4f  fixed %.1f%%  T(T(v))=v %.1f%%\n", k,
                  gisym::to_string(s.signs).c_str(), s.score, 100 * s.fixed_share, 100 * s.involution_share);
    }
    std::cout << "outputs in " << out_dir << "/\n";
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty()) throw UsageError{"no command (usage: gisym detect MESH [-o DIR] [options]; see gisym --help)"};
    if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
      print_help();
      return kExitOk;
    }
    if (args[0] == "--version") {
      std::cout << "gisym " << GISYM_VERSION << "\n";
      return kExitOk;
    }
    if (args[0] == "detect") {
      const std::vector<std::string> rest(args.begin() + 1, args.end());
      for (const auto& a : rest)
        if (a == "--help" || a == "-h") {
          print_help();
          return kExitOk;
        }
      return detect(rest);
    }
    throw UsageError{"unknown command '" + args[0] + "' (see gisym --help)"};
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
