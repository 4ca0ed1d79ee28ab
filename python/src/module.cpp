// The extension module creepkit._creepkit (docs/python.md); creepkit/__init__.py re-exports it.
#include "bindings.hpp"

#include "creepkit/version.hpp"

#include <filesystem>

namespace creepkit::python {

void register_errors(py::module_&) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::builtin_exception&) {
      throw;  // pybind11's own (value_error, index_error, …): its default translation
    } catch (const py::error_already_set&) {
      throw;
    } catch (const FileError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const std::filesystem::filesystem_error& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::out_of_range& e) {
      PyErr_SetString(PyExc_IndexError, e.what());
    } catch (const std::runtime_error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

}  // namespace creepkit::python

PYBIND11_MODULE(_creepkit, m) {
  m.doc() = "creepkit: affine fits, D2, local strain, correlations and fits of granular trajectories";
  m.attr("__version__") = creepkit::kVersion;
  m.attr("git_commit") = creepkit::kGitCommit;
  creepkit::python::register_errors(m);
  creepkit::python::init_box(m);
  creepkit::python::init_affine(m);
  creepkit::python::init_fits(m);
  creepkit::python::init_correlation(m);
  creepkit::python::init_trajectory(m);
  creepkit::python::init_analyze(m);
}
