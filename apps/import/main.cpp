// creepkit-import: a LAMMPS data file (creepkit-export's, or LAMMPS' own write_data of a packing jammed or
// run in LAMMPS) as a creepkit packing file, so that a packing made in LAMMPS can creep in creepkit. The
// configuration is read by io::read_lammps_data, turned into the symmetric gauge by
// io::state_from_lammps_data (the lattice coordinates kept, orientations rotated with the frame), its
// contacts evaluated under the model given here, and written by io::write_packing (temporary name, renamed
// when complete). See docs/lammps.md, "From LAMMPS to creepkit".
#include "cli.hpp"

#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/core/format.hpp"
#include "creepkit/io/lammps_data.hpp"
#include "creepkit/io/packing_file.hpp"
#include "creepkit/io/trajectory_reader.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace po = boost::program_options;
using namespace creepkit;

namespace {

std::string usage_text(const std::string& app) {
  return app + " DATA|DUMP -o PACKING.h5 [--shape octahedron] [--pressure P] [--modulus Y] [--volume V_P]\n"
         "                [--atom-style STYLE] [--quaternions SECTION] [--length-scale S] [options]\n\n"
         "Reads a LAMMPS data file (read_data/write_data format) or dump of grains with orientations and writes\n"
         "it as a creepkit packing (one-frame H5MD with contacts and /parameters) for creepkit-creep.\n"
         "  Atoms: atom_style sphere, ellipsoid, atomic, or hybrid of those (write_data writes 'Atoms # hybrid'\n"
         "    without the sub-styles: give them, e.g. --atom-style \"hybrid sphere ellipsoid\"); image flags,\n"
         "    if present, unwrap the positions. Grain ids are 0..N-1 in the order of ascending LAMMPS atom id.\n"
         "  Orientations (unit quaternions w x y z, body to lab): the Quaternions section (creepkit-export),\n"
         "    the section write_data writes for 'fix ID all property/atom d2_quat 4' (header 'ID # d_quat'),\n"
         "    or the Ellipsoids section of atom_style ellipsoid; --quaternions names one.\n"
         "  The cell: LAMMPS' box h_L (a1 = (lx,0,0), a2 = (xy,ly,0), a3 = (xz,yz,lz)) becomes creepkit's\n"
         "    symmetric h = sqrtm(h_L^T h_L) = R h_L: lattice coordinates are kept, orientations rotated by R\n"
         "    (recorded in /parameters/imported/rotation; LAMMPS vectors v_L map to v = R v_L).\n"
         "  The model: --shape (preset, in-sphere diameter 1 length unit after --length-scale), --modulus,\n"
         "    --volume (V_p; default the shape's volume, as creepkit-jam), and --pressure P, the pressure the\n"
         "    packing was jammed at (default: the internal pressure tr(sigma_int)/3 of the configuration under\n"
         "    this model, which is P for a packing jammed at P).\n"
         "  LAMMPS 2022-01's write_data prints the d2_quat values with 6 digits. For full precision import a\n"
         "    LAMMPS dump instead (recognised by its ITEM: TIMESTEP; the last snapshot is read):\n"
         "    write_dump all custom F.dump id x y z ix iy iz d2_quat[1] d2_quat[2] d2_quat[3] d2_quat[4] &\n"
         "      modify format float %.17g\n"
         "A LAMMPS restart file: 'creepkit-lmp' with 'read_restart FILE', the fix property/atom defined again,\n"
         "then write_dump (or write_data), and import that file (docs/lammps.md).";
}

/// True if the file starts as a LAMMPS dump ("ITEM: TIMESTEP"), not a data file.
bool is_dump(const std::string& path) {
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  return first.rfind("ITEM: TIMESTEP", 0) == 0;
}

/// The last snapshot of a LAMMPS dump in the form of a data file's contents: the box (triangular,
/// positions relative to its origin), ids, image counters, orientations.
io::LammpsData data_from_dump(const std::string& path, const std::string& quat_columns) {
  io::ReaderOptions ro;
  if (!quat_columns.empty()) {
    std::istringstream words(quat_columns);
    for (std::string w; words >> w;) ro.quat_columns.push_back(w);
  }
  const std::unique_ptr<io::TrajectoryReader> reader = io::open_trajectory(path, io::TrajectoryFormat::kLammps, ro);
  const core::Frame f = reader->read_frame(reader->n_frames() - 1);
  if (!f.has_orientation())
    throw std::runtime_error(path + ": ITEM: ATOMS: no quaternion columns (quatw quati quatj quatk, d2_quat[1..4], "
                             "c_X[1..4]; or name them with --quaternions \"W X Y Z\")");
  io::LammpsData d;
  d.title = path + " step " + std::to_string(f.step);
  d.box = f.cell;
  d.atom_style = "dump";
  d.orientation_section = "ITEM: ATOMS";
  d.id = f.id;
  d.position = f.position;
  d.has_image = f.has_image();
  d.image = f.has_image() ? f.image : std::vector<Eigen::Vector3i>(f.size(), Eigen::Vector3i::Zero());
  d.orientation = f.orientation;
  return d;
}

core::ContactModel make_model(const std::string& shape, double modulus, double volume) {
  core::ContactModel m;
  m.shapes = {core::make_shape(shape)};
  m.law.modulus = modulus;
  m.law.normalising_volume = volume > 0.0 ? volume : m.shapes[0].volume();
  m.validate();
  return m;
}

nlohmann::json matrix_json(const Eigen::Matrix3d& m) {
  nlohmann::json a = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) a.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string app = "creepkit-import";
  return app::run_app(app, [&]() {
    app::CommonOptions common;
    std::string input, output, shape = "octahedron";
    double modulus = 1.0, volume = 0.0, pressure = 0.0, length_scale = 1.0;
    io::LammpsDataOptions read_options;
    po::options_description opts("Import");
    opts.add_options()                                                                                         //
        ("output,o", po::value<std::string>(&output)->required(), "packing file to write (HDF5), written under a temporary name and renamed")  //
        ("shape", po::value<std::string>(&shape)->default_value("octahedron"), "grain shape preset: octahedron | cube | tetrahedron")  //
        ("pressure", po::value<double>(&pressure), "jamming pressure P [Y] (> 0); default: tr(sigma_int)/3 of the configuration")  //
        ("modulus", po::value<double>(&modulus)->default_value(1.0), "Young's modulus Y of the contact law [Y] (> 0)")  //
        ("volume", po::value<double>(&volume), "normalising volume V_p [d_p^3] (> 0); default the shape's volume")  //
        ("atom-style", po::value<std::string>(&read_options.atom_style), "atom style of the Atoms section (default: its header comment)")  //
        ("quaternions", po::value<std::string>(&read_options.orientation_section),
         "data file: the section with the quaternions (default: Quaternions, a d2_quat fix section, Ellipsoids); "
         "dump: the four columns \"W X Y Z\" (default quatw.., d2_quat[1..4], c_X[1..4])")  //
        ("length-scale", po::value<double>(&length_scale)->default_value(1.0), "d_p per length unit of the file (> 0)");
    po::options_description general("General");
    app::add_common_options(general, common);
    po::options_description visible;
    visible.add(opts).add(general);
    po::options_description hidden;
    hidden.add_options()("input", po::value<std::string>(&input)->required(), "LAMMPS data file");
    po::positional_options_description pos;
    pos.add("input", 1);
    po::variables_map vm;
    if (!app::parse_command_line(argc, argv, app, usage_text(app), visible, pos, vm, common, &hidden)) return 0;
    app::apply_threads(common.threads);
    if (vm.count("pressure") && !(pressure > 0.0 && std::isfinite(pressure))) throw po::error("--pressure must be > 0");
    if (vm.count("volume") && !(volume > 0.0 && std::isfinite(volume))) throw po::error("--volume must be > 0");
    if (!(modulus > 0.0 && std::isfinite(modulus))) throw po::error("--modulus must be > 0");
    if (!(length_scale > 0.0 && std::isfinite(length_scale))) throw po::error("--length-scale must be > 0");
    const core::ContactModel model = make_model(shape, modulus, volume);

    const io::LammpsData data =
        is_dump(input) ? data_from_dump(input, read_options.orientation_section) : io::read_lammps_data(input, read_options);
    io::LammpsImport imported;
    core::Evaluation ev;
    try {
      imported = io::state_from_lammps_data(data, length_scale);
      ev = core::evaluate_configuration(imported.state, model, core::EvaluationOptions{});
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(input + ": " + e.what());
    }
    if (!ev.ok())
      throw std::runtime_error(input + ": the contact evaluation flagged " + std::to_string(ev.n_flagged_grains) +
                               " grains (" + std::to_string(ev.n_pair_errors) + " pair errors)");
    if (!vm.count("pressure")) {
      if (!(ev.pressure > 0.0))
        throw std::runtime_error(input + ": the internal pressure is " + core::format_shortest(ev.pressure) +
                                 " (no contacts?); give --pressure");
      pressure = ev.pressure;
    }
    const nlohmann::json record = {{"file", input},
                                   {"title", data.title},
                                   {"atom_style", data.atom_style},
                                   {"orientation_section", data.orientation_section},
                                   {"length_scale", length_scale},
                                   {"rotation", matrix_json(imported.rotation)},
                                   {"internal_pressure", ev.pressure}};
    io::write_packing(output, imported.state, ev, io::model_parameters(model, pressure, {{"imported", record}}),
                      app::command_line(argc, argv));
    if (!common.quiet)
      std::cerr << app << ": wrote " << imported.state.size() << " grains, " << ev.n_contacts << " contacts, P = "
                << core::format_shortest(pressure) << (vm.count("pressure") ? "" : " (internal pressure)")
                << ", P_int = " << core::format_shortest(ev.pressure) << " to " << output << "\n";
    return 0;
  });
}
