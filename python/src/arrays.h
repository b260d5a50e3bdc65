#pragma once
// numpy arrays in and out of the library. In: a float64 array is checked (dtype, shape,
// finite values) and viewed in place through its strides, C or Fortran order alike; a
// wrong array is a TypeError/ValueError naming the argument and what it should be. Out:
// results are moved into numpy arrays that own them (no copy), and a model's own
// matrices are returned as read-only views of its memory.
#include <Eigen/Dense>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <string>

namespace tclvm::python {

namespace py = pybind11;
using Eigen::Index;

using MatrixView = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;
using VectorView = Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<Eigen::Dynamic>>;

enum class Missing { Forbidden, NanMarks };

// A 2-D float64 array named `name` (in messages), with `cols` columns unless -1, at least
// `min_rows` rows. Missing::NanMarks lets NaN through (it marks missing values); infinities
// are always refused. The view is valid while `a` is alive.
MatrixView matrix_view(const py::array& a, const std::string& name, Index cols = -1, Index min_rows = 1,
                       Missing missing = Missing::Forbidden);
// A 1-D float64 array of `size` entries unless -1, finite.
VectorView vector_view(const py::array& a, const std::string& name, Index size = -1);

// A numpy array owning the matrix (moved, not copied).
py::array to_numpy(Eigen::MatrixXd&& m);
py::array to_numpy(Eigen::VectorXd&& v);
// A read-only numpy view of memory owned by `owner` (kept alive by the array).
py::array readonly_view(const Eigen::MatrixXd& m, py::handle owner);
py::array readonly_view(const Eigen::VectorXd& v, py::handle owner);

}  // namespace tclvm::python
