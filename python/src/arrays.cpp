#include "arrays.h"

#include <cmath>
#include <sstream>

namespace tclvm::python {

namespace {
std::string shape_of(const py::array& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

void check_float64(const py::array& a, const std::string& name) {
  if (!a.dtype().is(py::dtype::of<double>()))
    throw py::type_error(name + ": dtype " + py::str(a.dtype()).cast<std::string>() +
                         ", expected float64 (convert with np.asarray(" + name + ", dtype=np.float64))");
}

// Element strides in doubles; numpy allows byte strides that are no multiple of 8
// (views of structured arrays), which Eigen cannot map.
Index element_stride(const py::array& a, int axis, const std::string& name) {
  const auto bytes = a.strides(axis);
  if (bytes % static_cast<py::ssize_t>(sizeof(double)) != 0)
    throw py::value_error(name + ": byte stride " + std::to_string(bytes) +
                          " is not a multiple of 8 (pass np.ascontiguousarray(" + name + "))");
  return static_cast<Index>(bytes / static_cast<py::ssize_t>(sizeof(double)));
}
}  // namespace

MatrixView matrix_view(const py::array& a, const std::string& name, Index cols, Index min_rows, Missing missing) {
  check_float64(a, name);
  if (a.ndim() != 2)
    throw py::value_error(name + ": shape " + shape_of(a) + ", expected a 2-D array (rows x " +
                          (cols < 0 ? std::string("columns") : std::to_string(cols)) + ")");
  const Index rows = a.shape(0), n = a.shape(1);
  if (cols >= 0 && n != cols)
    throw py::value_error(name + ": shape " + shape_of(a) + ", expected " + std::to_string(cols) + " columns");
  if (rows < min_rows || n < 1)
    throw py::value_error(name + ": shape " + shape_of(a) + ", expected at least " + std::to_string(min_rows) +
                          " row(s) and 1 column");
  const MatrixView v(static_cast<const double*>(a.data()), rows, n,
                     Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>(element_stride(a, 1, name), element_stride(a, 0, name)));
  for (Index i = 0; i < rows; ++i)
    for (Index j = 0; j < n; ++j) {
      const double x = v(i, j);
      if (std::isfinite(x) || (std::isnan(x) && missing == Missing::NanMarks)) continue;
      throw py::value_error(name + "[" + std::to_string(i) + ", " + std::to_string(j) + "] is " +
                            (std::isnan(x) ? "nan" : x > 0 ? "inf" : "-inf") +
                            (missing == Missing::NanMarks ? ": only NaN (a missing value) is allowed besides finite values"
                                                          : ": the values must be finite (NaN marks missing values in reconstruct() only)"));
    }
  return v;
}

VectorView vector_view(const py::array& a, const std::string& name, Index size) {
  check_float64(a, name);
  if (a.ndim() != 1 || (size >= 0 && a.shape(0) != size))
    throw py::value_error(name + ": shape " + shape_of(a) + ", expected (" +
                          (size < 0 ? std::string("n") : std::to_string(size)) + ",)");
  const VectorView v(static_cast<const double*>(a.data()), a.shape(0), Eigen::InnerStride<Eigen::Dynamic>(element_stride(a, 0, name)));
  for (Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw py::value_error(name + "[" + std::to_string(i) + "] is " + std::to_string(v[i]) + ": the values must be finite");
  return v;
}

namespace {
template <class M>
py::array owning(M&& m) {
  auto* heap = new M(std::move(m));
  py::capsule free_it(heap, [](void* p) { delete static_cast<M*>(p); });
  if constexpr (M::ColsAtCompileTime == 1)
    return py::array_t<double>({heap->size()}, {static_cast<py::ssize_t>(sizeof(double))}, heap->data(), free_it);
  else
    return py::array_t<double>({heap->rows(), heap->cols()},
                               {static_cast<py::ssize_t>(sizeof(double)), static_cast<py::ssize_t>(sizeof(double) * heap->rows())},
                               heap->data(), free_it);
}

py::array readonly(py::array a) {
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}
}  // namespace

py::array to_numpy(Eigen::MatrixXd&& m) { return owning(std::move(m)); }
py::array to_numpy(Eigen::VectorXd&& v) { return owning(std::move(v)); }

py::array readonly_view(const Eigen::MatrixXd& m, py::handle owner) {
  return readonly(py::array_t<double>({m.rows(), m.cols()},
                                      {static_cast<py::ssize_t>(sizeof(double)), static_cast<py::ssize_t>(sizeof(double) * m.rows())},
                                      m.data(), owner));
}
py::array readonly_view(const Eigen::VectorXd& v, py::handle owner) {
  return readonly(py::array_t<double>({v.size()}, {static_cast<py::ssize_t>(sizeof(double))}, v.data(), owner));
}

}  // namespace tclvm::python
