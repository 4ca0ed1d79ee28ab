// creepkit-cell: inspect a periodic cell — both gauges, the rotation between them, widths, volume, the
// minimum-image bound, and the Green–Lagrange strain against a reference cell — as JSON on stdout.
#include "cli.hpp"
#include "parse_numbers.hpp"

#include "creepkit/core/cell.hpp"
#include "creepkit/core/strain.hpp"

#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include <iostream>

namespace {

using creepkit::core::Cell;
using nlohmann::json;
namespace po = boost::program_options;

Cell cell_from(const po::variables_map& vm, const std::string& prefix) {
  using creepkit::app::parse_number_list;
  int given = 0;
  Cell c;
  auto mat = [](const std::vector<double>& v) {
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) m(r, k) = v[3 * r + k];
    return m;
  };
  if (vm.count(prefix + "h")) {
    c = Cell::from_h(mat(parse_number_list(vm[prefix + "h"].as<std::string>(), "--" + prefix + "h", 9)));
    ++given;
  }
  if (vm.count(prefix + "edges")) {
    c = Cell::from_edge_rows(mat(parse_number_list(vm[prefix + "edges"].as<std::string>(), "--" + prefix + "edges", 9)));
    ++given;
  }
  if (vm.count(prefix + "metric")) {
    const auto v = parse_number_list(vm[prefix + "metric"].as<std::string>(), "--" + prefix + "metric", 6);
    Eigen::Matrix3d g;  // Voigt order xx yy zz yz xz xy
    g << v[0], v[5], v[4], v[5], v[1], v[3], v[4], v[3], v[2];
    c = Cell::from_metric(g);
    ++given;
  }
  if (vm.count(prefix + "lammps")) {
    const auto v = parse_number_list(vm[prefix + "lammps"].as<std::string>(), "--" + prefix + "lammps", 6);
    c = Cell::from_lammps(v[0], v[1], v[2], v[3], v[4], v[5]);
    ++given;
  }
  if (given != 1)
    throw po::error("give exactly one of --" + prefix + "h, --" + prefix + "edges, --" + prefix + "metric, --" +
                    prefix + "lammps");
  return c;
}

json to_json(const Eigen::Matrix3d& m) {
  json a = json::array();
  for (int r = 0; r < 3; ++r) a.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return a;
}

}  // namespace

namespace po = boost::program_options;

int main(int argc, char** argv) {
  const std::string app = "creepkit-cell";
  return creepkit::app::run_app(app, [&]() {
    creepkit::app::CommonOptions common;
    po::options_description desc("Options (lengths in d_p; matrices row-major, comma-separated)");
    desc.add_options()                                                                           //
        ("h", po::value<std::string>(), "cell matrix h, 9 numbers; COLUMNS of h are lattice vectors")  //
        ("edges", po::value<std::string>(), "box edges, 9 numbers; ROWS are box vectors (H5MD box/edges)")  //
        ("metric", po::value<std::string>(), "metric g = h^T h, 6 numbers in Voigt order xx yy zz yz xz xy")  //
        ("lammps", po::value<std::string>(), "LAMMPS box lx,ly,lz,xy,xz,yz")                     //
        ("ref-h", po::value<std::string>(), "reference cell for the strain, as --h")             //
        ("ref-edges", po::value<std::string>(), "reference cell, as --edges")                    //
        ("ref-metric", po::value<std::string>(), "reference cell, as --metric")                  //
        ("ref-lammps", po::value<std::string>(), "reference cell, as --lammps");
    creepkit::app::add_common_options(desc, common);
    po::variables_map vm;
    po::positional_options_description pos;
    if (!creepkit::app::parse_command_line(argc, argv, app, app + " (--h|--edges|--metric|--lammps) M [--ref-… M]",
                                           desc, pos, vm, common))
      return 0;
    const Cell c = cell_from(vm, "");
    const Cell sym = c.symmetric_gauge();
    const Cell tri = c.triangular_gauge();
    json out;
    out["h"] = to_json(c.h());
    out["metric"] = to_json(c.metric());
    out["volume"] = c.volume();
    out["widths"] = {c.widths()(0), c.widths()(1), c.widths()(2)};
    out["max_cutoff"] = 0.5 * c.min_width();
    out["h_symmetric"] = to_json(sym.h());
    out["h_triangular"] = to_json(tri.h());
    out["rotation_from_triangular"] = to_json(c.rotation_from_triangular());
    out["lammps"] = {{"lx", tri.h()(0, 0)}, {"ly", tri.h()(1, 1)}, {"lz", tri.h()(2, 2)},
                     {"xy", tri.h()(0, 1)}, {"xz", tri.h()(0, 2)}, {"yz", tri.h()(1, 2)}};
    const bool has_ref = vm.count("ref-h") || vm.count("ref-edges") || vm.count("ref-metric") || vm.count("ref-lammps");
    if (has_ref) {
      const Cell ref = cell_from(vm, "ref-");
      const auto s = creepkit::core::cell_strain(c, ref);
      out["strain"] = {{"E", to_json(s.E)},          {"eps_v", s.eps_v},   {"gamma", s.gamma},
                       {"von_mises", s.von_mises},   {"eps_xx", s.eps_xx}, {"eps_transverse", s.eps_transverse},
                       {"volume_ratio", s.volume_ratio}};
    }
    std::cout << out.dump(2, ' ', false, json::error_handler_t::strict) << "\n";
    return 0;
  });
}
