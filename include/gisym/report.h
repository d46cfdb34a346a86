// Stage 8: the outputs of `gisym detect`: report.json and one symmetry-<k>.txt per symmetry.
#pragma once
#include <Eigen/Core>
#include <string>

#include "gisym/detector.h"
#include "gisym/evaluation.h"

namespace gisym {

// The report as JSON text (see docs/formats.md, "Output formats").
std::string report_json(const DetectReport& report, const DetectOptions& options);

// The note on the components left out (DetectReport::used_largest_component; "" without), which
// the report's notes hold and the command line prints when they were stray.
std::string largest_component_note(const DetectReport& report, const DetectOptions& options);

// What `gisym eval --json` prints (see docs/formats.md, "Measuring a map: gisym eval").
std::string evaluation_json(const Evaluation& evaluation);

// Writes report.json and symmetry-<k>.txt into `dir` (created if missing). Each file is written
// to a temporary name and renamed, and stale symmetry-*.txt files from earlier runs are removed
// only after the new files are in place, so a failed run never leaves a half-written file. The
// whole commit holds an exclusive flock on `dir` (concurrent runs into it commit one after the
// other: the last one's outputs remain, complete) and holds off interrupts (below).
// Throws gisym::Error (Computation, stage "write") on I/O failure.
// With options.colored, also symmetry-<k>.ply (ASCII PLY: V, F and the symmetry_colors() of
// each map), which needs the mesh as read: V (#V x 3) and F.
void write_outputs(const std::string& dir, const DetectReport& report, const DetectOptions& options,
                   const Eigen::MatrixXd& V = {}, const Eigen::MatrixXi& F = {});

// Makes SIGINT, SIGTERM and SIGHUP end the process at once (by the signal, as without a
// handler), except during write_outputs()'s commit, which they end after it: a run interrupted
// leaves its complete outputs or none, and no temporary file. For a program's main().
void install_interrupt_handlers();

// Before a run: throws what write_outputs() would (Computation, stage "write") when `dir` clearly
// cannot be created or written to (a file at it or on its path, or its nearest existing
// ancestor not a writable directory), so that a long run does not fail only at its end. Creates
// nothing; write_outputs() still reports what this cannot foresee (a full disk, say).
void check_output_dir(const std::string& dir);

}  // namespace gisym
