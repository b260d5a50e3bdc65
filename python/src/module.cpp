// tclvm._core: the C++ library for Python. Library errors keep their message and become
// tclvm.Error (ParseError and NumericalError below it); the Python package (tclvm/)
// adds the keyword-argument front of train() and the documentation.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "util/error.h"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  m.doc() = "tclvm's C++ library (GP-LVM with FITC, GPDM dynamics, back-constraints) for Python";
  m.attr("__version__") = TCLVM_VERSION;
  // Translators run most recently registered first, so the subclasses come after Error.
  static py::exception<tclvm::Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<tclvm::ParseError> parse_error(m, "ParseError", error.ptr());
  static py::exception<tclvm::NumericalError> numerical_error(m, "NumericalError", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const tclvm::ParseError& e) {
      parse_error(e.what());
    } catch (const tclvm::NumericalError& e) {
      numerical_error(e.what());
    } catch (const tclvm::Error& e) {
      error(e.what());
    }
  });
  tclvm::python::bind_model(m);
  tclvm::python::bind_train(m);
  tclvm::python::bind_data(m);
  tclvm::python::bind_bvh(m);
}
