// The `tableclear._tableclear` extension: the C++ library for Python (issue 19). The package
// `tableclear` (python/tableclear/__init__.py) re-exports it with the exception classes and the
// documents as dicts; see docs/python.md for the API.

#include <cmath>
#include <new>

#include <pybind11/eigen.h>
#include <Eigen/Geometry>

#include "convert.hpp"
#include "tableclear/core/error.hpp"

namespace tableclear::python {

py::array_t<double> poseToArray(const Pose& pose) {
  py::array_t<double> out({4, 4});
  auto m = out.mutable_unchecked<2>();
  const Eigen::Matrix4d& t = pose.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = t(r, c);
  return out;
}

Pose poseFromArray(const py::handle& array, const std::string& what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    throw InputError(ExitCode::kUsage, what + ": expected a 4x4 array (a homogeneous transform)");
  const auto m = a.unchecked<2>();
  Eigen::Matrix4d t;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t(r, c) = m(r, c);
  if (!t.allFinite()) throw InputError(ExitCode::kUsage, what + ": has a non-finite entry");
  const Eigen::Matrix3d rot = t.topLeftCorner<3, 3>();
  if ((rot.transpose() * rot - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      rot.determinant() < 0.0 || (t.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    throw InputError(ExitCode::kUsage,
                     what +
                         ": the upper-left 3x3 block is not a rotation or the last row is not "
                         "[0, 0, 0, 1]");
  Pose pose = Pose::Identity();
  pose.linear() = rot;
  pose.translation() = t.topRightCorner<3, 1>();
  return pose;
}

py::array_t<double> pointsToArray(const std::vector<Eigen::Vector3d>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto m = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < m.shape(0); ++i)
    for (int k = 0; k < 3; ++k) m(i, k) = points[static_cast<std::size_t>(i)][k];
  return out;
}

py::array_t<double> vectorToArray(const Eigen::VectorXd& v) {
  py::array_t<double> out(v.size());
  auto m = out.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < v.size(); ++i) m(i) = v[i];
  return out;
}

py::array_t<double> vector3ToArray(const Eigen::Vector3d& v) { return vectorToArray(v); }

namespace {

/// Raises the Python class of tableclear.errors for `code` with `message`.
void raise(tableclear::ExitCode code, const char* message) {
  py::object errors = py::module_::import("tableclear.errors");
  py::object cls = errors.attr("error_for_exit_code")(static_cast<int>(code));
  PyErr_SetObject(cls.ptr(), py::str(message).ptr());
}

}  // namespace

void bindErrors(py::module_& m) {
  // The CLI's exit-code classes (core/error.hpp, docs/cli.md): InputError carries its code (an
  // invalid option or argument is an InvalidArgument, bad usage: 30), as the CLI maps it; any
  // other std::exception is an internal error (40). Python's own errors (raised inside a Python
  // environment's callbacks) and pybind11's pass through unchanged.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::error_already_set&) {
      throw;
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const InputError& e) {
      raise(e.code(), e.what());
    } catch (const std::exception& e) {
      raise(ExitCode::kInternal, e.what());
    }
  });
  m.def(
      "_raise_input_error",
      [](int code, const std::string& message) {
        throw InputError(static_cast<ExitCode>(code), message);
      },
      "Raises the C++ InputError of `code` (for the tests of the exception mapping).");
}

}  // namespace tableclear::python

PYBIND11_MODULE(_tableclear, m) {
  namespace tp = tableclear::python;
  m.doc() = "tableclear's C++ library: perception, state, planning, reachability and the loop";
  m.attr("__version__") = TABLECLEAR_VERSION;
  tp::bindErrors(m);
  tp::bindPerception(m);
  tp::bindScene(m);
  tp::bindSymbolic(m);
  tp::bindLoop(m);
  tp::bindCalibration(m);
}
