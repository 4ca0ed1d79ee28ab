// creepkit.Frame and creepkit.open_trajectory (io::TrajectoryReader: creepkit and foreign H5MD, LAMMPS dumps;
// docs/file-format.md). Frame arrays are views of the frame (no copy), except orientations, which come as
// (w, x, y, z) rows, and contacts.
#include "arrays.hpp"
#include "frames.hpp"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>

namespace creepkit::python {
namespace {

using core::Frame;

template <typename T>
py::array view_of(const py::object& self, const T* data, std::vector<py::ssize_t> shape) {
  return py::array_t<T>(shape, data, self);
}

Frame make_frame(const core::Cell& box, const Doubles& positions, const py::object& ids, const py::object& images,
                 const py::object& orientations, double time, std::int64_t step) {
  Frame f;
  f.cell = box;
  f.time = time;
  f.step = step;
  const std::span<const Eigen::Vector3d> r = rows3(positions, "positions");
  f.position.assign(r.begin(), r.end());
  if (ids.is_none()) {
    f.id.resize(r.size());
    for (std::size_t i = 0; i < r.size(); ++i) f.id[i] = static_cast<std::int64_t>(i);
  } else {
    const Int64s a = Int64s::ensure(ids);
    if (!a || a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != r.size())
      bad_value("ids: expected " + std::to_string(r.size()) + " integer ids");
    f.id.assign(a.data(), a.data() + r.size());
  }
  f.image = images_of(images, r.size(), "images");
  if (!orientations.is_none()) {
    const Doubles q = Doubles::ensure(orientations);
    if (!q || q.ndim() != 2 || q.shape(1) != 4 || static_cast<std::size_t>(q.shape(0)) != r.size())
      bad_value("orientations: expected an (N, 4) array of unit quaternions (w, x, y, z)");
    for (std::size_t i = 0; i < r.size(); ++i)
      f.orientation.emplace_back(q.at(i, 0), q.at(i, 1), q.at(i, 2), q.at(i, 3));
  }
  return f;
}

py::object orientations_of(const Frame& f) {
  if (!f.has_orientation()) return py::none();
  py::array_t<double> a(std::vector<py::ssize_t>{static_cast<py::ssize_t>(f.size()), 4});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < f.size(); ++i) {
    const auto& q = f.orientation[i];
    w(i, 0) = q.w(), w(i, 1) = q.x(), w(i, 2) = q.y(), w(i, 3) = q.z();
  }
  return a;
}

py::object contacts_of(const Frame& f) {
  if (!f.contacts) return py::none();
  std::vector<std::int64_t> ij;
  ij.reserve(2 * f.contacts->size());
  for (const auto& c : *f.contacts) ij.push_back(c.i), ij.push_back(c.j);
  const auto m = static_cast<py::ssize_t>(f.contacts->size());
  return to_numpy(std::move(ij), {m, 2});
}

py::object contact_volumes_of(const Frame& f) {
  if (!f.contacts) return py::none();
  std::vector<double> v;
  for (const auto& c : *f.contacts) v.push_back(c.volume);
  return to_numpy(std::move(v));
}

Frame frame_at(Trajectory& t, std::int64_t k) {
  const std::int64_t n = t.reader->n_frames();
  if (k < 0) k += n;
  if (k < 0 || k >= n) throw py::index_error("frame " + std::to_string(k) + " of a trajectory of " + std::to_string(n));
  py::gil_scoped_release release;
  return file_call([&] { return t.reader->read_frame(k); });
}

Trajectory open_file(const std::filesystem::path& path, const std::string& format, double length_scale,
                double time_per_step, const std::optional<std::vector<std::string>>& quat_columns) {
  io::ReaderOptions o;
  o.length_scale = length_scale;
  o.time_per_step = time_per_step;
  if (quat_columns) o.quat_columns = *quat_columns;
  const io::TrajectoryFormat f = io::parse_trajectory_format(format);
  py::gil_scoped_release release;
  return Trajectory{file_call([&] { return io::open_trajectory(path, f, o); })};
}

}  // namespace

void init_trajectory(py::module_& m) {
  py::class_<Frame>(m, "Frame", "One snapshot: box, positions (N, 3) Cartesian [d_p], ids, and what the file holds.")
      .def(py::init(&make_frame), py::arg("box"), py::arg("positions"), py::kw_only(), py::arg("ids") = py::none(),
           py::arg("images") = py::none(), py::arg("orientations") = py::none(), py::arg("time") = 0.0,
           py::arg("step") = 0,
           "A frame from arrays: ids (default 0..N-1), images (N, 3) integer counters, orientations (N, 4) (w, x, y, z).")
      .def_readonly("time", &Frame::time)
      .def_readonly("step", &Frame::step)
      .def_readonly("box", &Frame::cell)
      .def_readonly("kind", &Frame::kind, "frame-kind bitmask (1 start, 2 log, 4 uniform, 8 requested)")
      .def("__len__", &Frame::size)
      .def_property_readonly("positions", [](const py::object& self) {
        const auto& f = self.cast<const Frame&>();
        return view_of(self, reinterpret_cast<const double*>(f.position.data()), {static_cast<py::ssize_t>(f.size()), 3});
      }, "(N, 3) Cartesian positions [d_p] (a view), wrapped or not: see images")
      .def_property_readonly("ids", [](const py::object& self) {
        const auto& f = self.cast<const Frame&>();
        return view_of(self, f.id.data(), {static_cast<py::ssize_t>(f.id.size())});
      })
      .def_property_readonly("images", [](const py::object& self) -> py::object {
        const auto& f = self.cast<const Frame&>();
        if (!f.has_image()) return py::none();
        return view_of(self, reinterpret_cast<const int*>(f.image.data()), {static_cast<py::ssize_t>(f.size()), 3});
      }, "(N, 3) int32 image counters, or None")
      .def_property_readonly("orientations", &orientations_of, "(N, 4) unit quaternions (w, x, y, z), or None")
      .def_property_readonly("contacts", &contacts_of, "(M, 2) index pairs of the stored contacts, or None")
      .def_property_readonly("contact_volumes", &contact_volumes_of, "(M,) overlap volumes [d_p^3] (NaN unknown), or None")
      .def("unwrapped_positions", [](const Frame& f) { return to_numpy(f.unwrapped_position()); },
           "h (h^-1 r + image) [d_p]");

  py::class_<Trajectory>(m, "Trajectory", "An opened trajectory: len(), indexing and iteration give Frames.")
      .def("__len__", [](const Trajectory& t) { return t.reader->n_frames(); })
      .def("__getitem__", &frame_at, py::arg("k"))
      .def_property_readonly("n_grains", [](const Trajectory& t) { return t.reader->n_grains(); })
      .def_property_readonly("times", [](const Trajectory& t) { return to_numpy(std::vector<double>(t.reader->times())); })
      .def_property_readonly("steps", [](const Trajectory& t) { return to_numpy(std::vector<std::int64_t>(t.reader->steps())); })
      .def_property_readonly("kinds", [](const Trajectory& t) { return to_numpy(std::vector<std::uint8_t>(t.reader->kinds())); })
      .def_property_readonly("has_contacts", [](const Trajectory& t) { return t.reader->has_contacts(); })
      .def_property_readonly("warnings", [](const Trajectory& t) { return t.reader->warnings(); })
      .def_property_readonly("path", [](const Trajectory& t) { return t.reader->path(); })
      .def_property_readonly("parameters", [](const Trajectory& t) -> py::object {
        const auto p = t.reader->parameters();
        if (!p) return py::none();
        return py::module_::import("json").attr("loads")(p->dump());
      }, "the file's /parameters as a dict (creepkit H5MD), or None");

  m.def("open_trajectory", &open_file, py::arg("path"), py::arg("format") = "auto", py::kw_only(),
        py::arg("length_scale") = 1.0, py::arg("time_per_step") = 0.0, py::arg("quat_columns") = py::none(),
        R"(Opens a creepkit or foreign H5MD file or a LAMMPS text dump (format auto | h5md | lammps).
length_scale multiplies every length [d_p per file unit]; time_per_step > 0 sets time = step x it.
quat_columns: LAMMPS quaternion columns (w, x, y, z) by name. Raises OSError for a file it cannot read.)");
}

}  // namespace creepkit::python
