// Array-like -> Eigen conversions shared by the binders. Each validates shape and finiteness
// before reading memory and names the argument in its InvalidArgument.
#pragma once

#include <memory>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "legible/robot/robot_model.hpp"
#include "legible/world/scene.hpp"
#include "legible/core/types.hpp"

namespace legible::python {

using RobotHolder = std::shared_ptr<RobotModel>;
using SceneHolder = std::shared_ptr<Scene>;
using Matrix4R = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>;

/// `obj` as a C-contiguous float64 array (null if numpy cannot convert it). Complex input
/// raises TypeError naming `arg`: a cast to float64 would drop the imaginary part silently.
inline pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast> realArray(
    const pybind11::object& obj, const std::string& arg) {
  namespace py = pybind11;
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  if (!py::isinstance<Array>(obj)) {
    py::array any;
    try {
      any = py::array::ensure(obj);
    } catch (const py::error_already_set&) {
      return Array();
    }
    if (any && any.dtype().kind() == 'c') throw py::type_error(arg + " must be real, got complex numbers");
  }
  return Array::ensure(obj);
}

/// A 2-D float64 array-like as a row-major matrix.
inline RowMatrix toMatrix(const pybind11::object& obj, const std::string& arg) {
  namespace py = pybind11;
  const auto arr = realArray(obj, arg);
  if (!arr) throw InvalidArgument(arg + " must be an array of numbers");
  if (arr.ndim() != 2)
    throw InvalidArgument(arg + " must be 2-D, got " + std::to_string(arr.ndim()) + " dimensions");
  RowMatrix m = Eigen::Map<const RowMatrix>(arr.data(), arr.shape(0), arr.shape(1));
  requireFinite(m, arg);
  return m;
}

/// A 1-D float64 array-like, of length `n` unless n < 0; +-inf only when `allow_infinite`
/// (limits of continuous joints), NaN never.
inline Vector toVector(const pybind11::object& obj, const std::string& arg, Eigen::Index n = -1,
                       bool allow_infinite = false) {
  namespace py = pybind11;
  const auto arr = realArray(obj, arg);
  if (!arr || arr.ndim() != 1) throw InvalidArgument(arg + " must be a 1-D array of numbers");
  if (n >= 0 && arr.shape(0) != n)
    throw InvalidArgument(arg + " must have " + std::to_string(n) + " entries, got " +
                          std::to_string(arr.shape(0)));
  Vector v = Eigen::Map<const Vector>(arr.data(), arr.shape(0));
  if (!allow_infinite) requireFinite(v, arg);
  if (v.hasNaN()) throw InvalidArgument(arg + " contains NaN");
  return v;
}

/// A (4, 4) homogeneous transform whose top-left block is a rotation (re-orthonormalised).
inline Pose toPose(const pybind11::object& obj, const std::string& arg) {
  namespace py = pybind11;
  const auto arr = realArray(obj, arg);
  if (!arr || arr.ndim() != 2 || arr.shape(0) != 4 || arr.shape(1) != 4)
    throw InvalidArgument(arg + " must be a (4, 4) homogeneous transform");
  const Eigen::Matrix4d M = Eigen::Map<const Matrix4R>(arr.data());
  requireFinite(M, arg);
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0)
    throw InvalidArgument(arg + " must have a rotation (orthonormal, det +1) in its top-left 3x3");
  Pose T = Pose::Identity();
  T.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  T.translation() = M.block<3, 1>(0, 3);
  return T;
}

}  // namespace legible::python
