#pragma once
// The parts of the module, one file each (box, affine, fits, correlation, trajectory, analyze), and the error
// convention they share: the library's std::invalid_argument and std::runtime_error become ValueError with
// the library's message; a failure to read or write a file becomes OSError (FileError below).
#include <pybind11/pybind11.h>

#include <stdexcept>
#include <string>

namespace creepkit::python {

namespace py = pybind11;

/// A file could not be read or written: raised as OSError with the message.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs f; a std::runtime_error (the readers' and writers' one-line "<file>: …" errors) becomes FileError.
template <typename F>
decltype(auto) file_call(F&& f) {
  try {
    return f();
  } catch (const FileError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw FileError(e.what());
  }
}

void register_errors(py::module_& m);
void init_box(py::module_& m);
void init_affine(py::module_& m);
void init_fits(py::module_& m);
void init_correlation(py::module_& m);
void init_trajectory(py::module_& m);
void init_analyze(py::module_& m);

}  // namespace creepkit::python
