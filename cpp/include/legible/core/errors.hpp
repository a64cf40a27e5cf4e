// Typed exceptions of the legible core. Messages name the offending argument and what was
// expected; the Python bindings map each type to a Python exception (see bindings/module.cpp).
#pragma once

#include <stdexcept>
#include <string>

namespace legible {

/// A caller passed a value of the wrong shape, size, range or kind (maps to ValueError).
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A robot description could not be turned into a model: malformed URDF, unknown or
/// unconnected link, unsupported joint (maps to legible.ModelError, a ValueError).
class ModelError : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

/// A file named by the caller could not be read or parsed (maps to legible.FileError, an OSError).
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A planner could not be set up or run (maps to legible.PlanningError, a RuntimeError).
/// Not used for "no plan found": that is a Result with a status.
class PlanningError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace legible
