// The options of `gisym detect`, described once: the CLI parses and prints them from this table
// and the report records them from it. Defaults live in the DetectOptions structs.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "gisym/detector.h"

namespace gisym {

struct OptionSpec {
  std::string name;         // without the leading "--"
  std::string value_name;   // empty for a flag
  std::string help;
  std::function<std::string(const DetectOptions&)> get;                 // the value as text
  std::function<void(DetectOptions&, const std::string& value)> set;    // throws std::invalid_argument
  bool common = false;      // listed by `gisym --help`; every option by `gisym --help-all`
};

const std::vector<OptionSpec>& detect_option_specs();

// The row of the option `name` (without the leading "--"), or nullptr.
const OptionSpec* find_detect_option(const std::string& name);

// Sets the option `name` (without "--") from `text` ("" for a flag): the CLI's and the Python
// module's one way in. Throws std::invalid_argument, its message starting with the option's --name.
void set_detect_option(DetectOptions& options, const std::string& name, const std::string& text);

// The bounds between options (--solve-vertices against --dims), checked once all are set:
// throws std::invalid_argument, its message starting with the option's --name.
void check_option_bounds(const DetectOptions& options);

}  // namespace gisym
