// gisym's error type: every failure the library reports is one of these, with a one-line message.
#pragma once
#include <stdexcept>
#include <string>

namespace gisym {

// What went wrong, which the CLI maps to its documented exit status.
enum class ErrorKind {
  Input,        // unreadable or invalid input (exit status 3)
  Computation,  // a numerical stage failed (exit status 4)
  Interrupted,  // stopped by its caller (StopScope in gisym/parallel.h); the CLI never asks for it
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

inline Error input_error(const std::string& file, const std::string& problem) {
  return Error(ErrorKind::Input, file + ": " + problem);
}
inline Error computation_error(const std::string& stage, const std::string& problem) {
  return Error(ErrorKind::Computation, stage + ": " + problem);
}

}  // namespace gisym
