#pragma once
// Conversions between tableclear's C++ types and the NumPy arrays the Python API speaks, and
// the registration functions of each part of the module (one .cpp each).
//
// Conventions: poses are 4×4 float64 arrays (homogeneous transforms, "a_to_b" maps points of
// frame a into frame b); point sets are N×3 float64 arrays; clouds are N×3 or H×W×3 float arrays
// (float32 inside); colours uint8 of the same shape.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "tableclear/core/pose.hpp"

namespace tableclear::python {

namespace py = pybind11;

/// A 4×4 homogeneous transform as a NumPy array (a copy).
py::array_t<double> poseToArray(const Pose& pose);
/// A 4×4 array (any float dtype) as a Pose. \throws InputError (kUsage) naming `what` when it is
/// not 4×4, not finite, or its rotation block is not a rotation (within 1e-6).
Pose poseFromArray(const py::handle& array, const std::string& what);

/// N×3 float64 array of the points (a copy).
py::array_t<double> pointsToArray(const std::vector<Eigen::Vector3d>& points);
/// A length-n float64 vector.
py::array_t<double> vectorToArray(const Eigen::VectorXd& v);
py::array_t<double> vector3ToArray(const Eigen::Vector3d& v);

// Registration, one per part of the module (bind_*.cpp).
void bindErrors(py::module_& m);
void bindPerception(py::module_& m);
void bindScene(py::module_& m);
void bindSymbolic(py::module_& m);
void bindLoop(py::module_& m);
void bindCalibration(py::module_& m);

}  // namespace tableclear::python
