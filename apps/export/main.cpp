// creepkit-export: a stored trajectory (creepkit H5MD, any H5MD 1.1 file, LAMMPS dump) as a LAMMPS text dump
// or extended XYZ for OVITO (which cannot read H5MD), with orientations, the grain shape (a Wavefront .obj
// beside the output) and, optionally, per-grain results of one interval of a creepkit-analyze file.
// See docs/fit-and-export.md.
#include "cli.hpp"
#include "parse_numbers.hpp"
#include "frame_export.hpp"
#include "lammps_data.hpp"

#include "creepkit/core/format.hpp"
#include "creepkit/io/atomic_file.hpp"
#include "creepkit/io/result_file.hpp"
#include "creepkit/io/trajectory_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace creepkit;

namespace {

/// Frame indices for --frames all | log | uniform | requested | K,K,...
std::vector<std::int64_t> select_frames(const std::string& spec, const io::TrajectoryReader& reader) {
  const std::int64_t nf = reader.n_frames();
  std::vector<std::int64_t> out;
  std::uint8_t bit = 0;
  if (spec == "all") {
    for (std::int64_t k = 0; k < nf; ++k) out.push_back(k);
    return out;
  }
  if (spec == "log") bit = core::kFrameLog;
  else if (spec == "uniform") bit = core::kFrameUniform;
  else if (spec == "requested") bit = core::kFrameRequested;
  if (bit) {
    const auto& kinds = reader.kinds();
    for (std::int64_t k = 0; k < nf; ++k)
      if (kinds[static_cast<std::size_t>(k)] & (bit | core::kFrameStart)) out.push_back(k);
    if (out.empty())
      throw std::runtime_error(reader.path().string() + ": no frame of kind '" + spec +
                               "' (frame kinds are stored by creepkit-creep only; use --frames all or K,K,...)");
    return out;
  }
  std::size_t pos = 0;
  while (pos <= spec.size()) {
    const std::size_t end = spec.find(',', pos);
    const std::string tok = spec.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    std::size_t used = 0;
    long long v = -1;
    try {
      v = std::stoll(tok, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != tok.size())
      throw po::error("--frames: '" + tok + "' is not all | log | uniform | requested or a frame index list K,K,...");
    if (v < 0 || v >= nf)
      throw std::runtime_error("--frames: frame " + tok + " is outside [0, " + std::to_string(nf) + ") of " +
                               reader.path().string());
    out.push_back(v);
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  return out;
}

/// Per-grain γ_i, D²_i, ε_xx,i, valid of one interval of an analysis file, in the order of `ids`.
/// `interval` is a pair index K (row of /pairs) or "TA:TB" (times [t_0], matched within 1e-9 relative).
creepkit::app::exporter::GrainColumns read_grain_columns(const fs::path& file, const std::string& interval,
                                          const std::vector<std::int64_t>& ids) {
  const std::string f = file.string();
  if (!fs::exists(file)) throw std::runtime_error(f + ": no such file");
  const std::vector<double> t_a = io::read_double_dataset(file, "/pairs/t_a").data;
  const std::vector<double> t_b = io::read_double_dataset(file, "/pairs/t_b").data;
  const auto np = static_cast<std::int64_t>(t_a.size());
  if (np == 0) throw std::runtime_error(f + ": /pairs/t_a: no interval in the file");
  std::int64_t p = -1;
  const std::size_t colon = interval.find(':');
  auto parse_double = [&](const std::string& tok) {
    const std::optional<double> v = creepkit::app::parse_finite_number(tok);
    if (!v) throw po::error("--interval: '" + interval + "' is not a pair index K or times TA:TB [t_0]");
    return *v;
  };
  if (colon == std::string::npos) {
    std::size_t used = 0;
    long long v = -1;
    try {
      v = std::stoll(interval, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != interval.size())
      throw po::error("--interval: '" + interval + "' is not a pair index K or times TA:TB [t_0]");
    if (v < 0 || v >= np)
      throw std::runtime_error(f + ": /pairs: interval " + interval + " is outside [0, " + std::to_string(np) + ")");
    p = v;
  } else {
    const double ta = parse_double(interval.substr(0, colon)), tb = parse_double(interval.substr(colon + 1));
    auto close = [](double x, double y) { return std::abs(x - y) <= 1e-9 * std::max(std::abs(x), std::abs(y)); };
    for (std::int64_t k = 0; k < np; ++k)
      if (close(t_a[static_cast<std::size_t>(k)], ta) && close(t_b[static_cast<std::size_t>(k)], tb)) p = k;
    if (p < 0)
      throw std::runtime_error(f + ": /pairs: no interval with t_a = " + core::format_number(ta, 10) +
                               " and t_b = " + core::format_number(tb, 10) + " (within 1e-9 relative; " +
                               std::to_string(np) + " intervals, the first " +
                               core::format_number(t_a[0], 10) + ":" + core::format_number(t_b[0], 10) + ")");
  }
  const std::vector<std::int64_t> aid = io::read_int_dataset(file, "/grains/id").data;
  const auto na = static_cast<std::int64_t>(aid.size());
  auto row = [&](const std::string& name) {
    io::ResultDataset<double> d = io::read_double_dataset(file, name);
    if (d.dims.size() != 2 || d.dims[0] != np || d.dims[1] != na)
      throw std::runtime_error(f + ": " + name + ": shape is not [" + std::to_string(np) + "][" + std::to_string(na) + "]");
    return d.data;
  };
  const std::vector<double> gamma = row("/grains/gamma"), d2 = row("/grains/D2"), exx = row("/grains/eps_xx");
  const io::ResultDataset<std::int64_t> valid = io::read_int_dataset(file, "/grains/valid");
  if (valid.size() != np * na)
    throw std::runtime_error(f + ": /grains/valid: shape is not [" + std::to_string(np) + "][" + std::to_string(na) + "]");
  creepkit::app::exporter::GrainColumns c;
  c.interval = "pair " + std::to_string(p) + ": t_a = " + core::format_number(t_a[static_cast<std::size_t>(p)]) +
               ", t_b = " + core::format_number(t_b[static_cast<std::size_t>(p)]);
  for (std::int64_t id : ids) {
    const auto it = std::lower_bound(aid.begin(), aid.end(), id);
    if (it == aid.end() || *it != id)
      throw std::runtime_error(f + ": /grains/id: no grain id " + std::to_string(id) +
                               " of the trajectory (analysis of another trajectory?)");
    const std::size_t k = static_cast<std::size_t>(p * na + (it - aid.begin()));
    c.gamma.push_back(gamma[k]);
    c.d2.push_back(d2[k]);
    c.eps_xx.push_back(exx[k]);
    c.valid.push_back(valid.data[k]);
  }
  return c;
}

std::string shape_name(const io::TrajectoryReader& reader, std::vector<std::string>& warnings) {
  if (const auto p = reader.parameters()) {
    if (p->contains("shape")) {
      const auto& s = (*p)["shape"];
      if (s.is_string()) return s.get<std::string>();
      if (s.is_object() && s.contains("name") && s["name"].is_string()) return s["name"].get<std::string>();
    }
  }
  warnings.push_back(reader.path().string() + ": no /parameters shape: the shape file is a regular octahedron");
  return "octahedron";
}

void write_text(const fs::path& path, const std::string& text) {
  io::AtomicFile file(path);
  std::FILE* fp = std::fopen(file.temp_path().c_str(), "w");
  if (!fp) throw std::runtime_error(path.string() + ": cannot open for writing");
  const bool ok = std::fwrite(text.data(), 1, text.size(), fp) == text.size();
  if (std::fclose(fp) != 0 || !ok) throw std::runtime_error(path.string() + ": write failed");
  file.commit();
}

}  // namespace

namespace {

/// The --help text of creepkit-export.
std::string usage_text(const std::string& app) {
  return app + " TRAJ.h5 --format lammps-dump|extxyz|lammps-data -o OUT [--frames all|log|uniform|requested|K,K,..]\n"
          "                [--analysis ANALYSIS.h5 --interval K|TA:TB] [options]\n\n"
          "Writes the frames of a trajectory for OVITO: positions [d_p] wrapped into the cell with image\n"
          "counters (LAMMPS ix iy iz / extxyz map_shift), orientation quaternions, grain ids, and with\n"
          "--analysis the per-grain gamma, D2, eps_xx, valid of one interval (the same values on every frame).\n"
          "Every frame is rotated into LAMMPS' triangular cell (a1 along x, a2 in the xy plane), positions and\n"
          "orientations with it; numbers are written as the shortest decimal that reads back exactly.\n"
          "  lammps-dump: ITEM: ATOMS id type x y z ix iy iz quatw quati quatj quatk [gamma D2 eps_xx valid];\n"
          "    OVITO maps quatw..quatk to Orientation.W/X/Y/Z by itself.\n"
          "  extxyz: Properties=species:S:1:pos:R:3:orientation:R:4:id:I:1:map_shift:I:3[...]; the\n"
          "    orientation columns are in OVITO's order X Y Z W.\n"
          "  lammps-data: one frame for LAMMPS' read_data (atom_style sphere, LAMMPS atom ID = grain id + 1,\n"
          "    diameter d_p, mass = grain volume) with a Quaternions section (w x y z) for\n"
          "    'fix q all property/atom d2_quat 4 ghost yes' and 'read_data FILE fix q NULL Quaternions'\n"
          "    (docs/lammps.md); no shape file.\n"
          "The grain shape is written beside the output as a Wavefront .obj (in-sphere diameter 1 = 1 length\n"
          "unit of the export). To see the grains in OVITO: File > Load File (the export), then in the pipeline\n"
          "open Particle types, select the type (lammps-dump: type 1; extxyz: the shape name), set its shape to\n"
          "the user-defined mesh (Load shape...) and pick the .obj; keep the per-type radius out of the scaling\n"
          "(the mesh already has its true size). Orientation then rotates each grain, body frame to lab frame.";
}

}  // namespace

int main(int argc, char** argv) {
  const std::string app = "creepkit-export";
  return creepkit::app::run_app(app, [&]() {
    creepkit::app::CommonOptions common;
    std::string input, output, format, frames = "all", analysis, interval, shape_file, traj_format = "auto";
    po::options_description opts("Export");
    opts.add_options()                                                                                            //
        ("format", po::value<std::string>(&format)->required(),
         "lammps-dump | extxyz | lammps-data (one frame as a LAMMPS data file, atom_style sphere + Quaternions)")                          //
        ("output,o", po::value<std::string>(&output)->required(),
         "output file (all frames in one file), written under a temporary name and renamed")                     //
        ("frames", po::value<std::string>(&frames)->default_value("all"),
         "all | log | uniform | requested (creepkit frame kinds, with the start frame) | K,K,... (frame indices); "
         "lammps-data takes exactly one frame, by default the last")  //
        ("analysis", po::value<std::string>(&analysis),
         "creepkit-analyze result: add its per-grain gamma, D2 [d_p^2], eps_xx and valid of one interval to "
         "every exported frame")                                                                                 //
        ("interval", po::value<std::string>(&interval),
         "with --analysis: pair index K (row of /pairs, 0-based) or TA:TB (times [t_0], within 1e-9 relative)")  //
        ("shape-file", po::value<std::string>(&shape_file),
         "where to write the grain shape (Wavefront .obj, in-sphere diameter 1); default OUTPUT without its "
         "extension + .<shape>.obj")                                                                             //
        ("no-time", "LAMMPS dump: omit ITEM: TIME (MDAnalysis 2.4 cannot read it; time = step then)")            //
        ("input-format", po::value<std::string>(&traj_format)->default_value("auto"), "input format: auto | h5md | lammps");
    po::options_description general("General");
    creepkit::app::add_common_options(general, common);
    po::options_description visible;
    visible.add(opts).add(general);
    po::options_description hidden;
    hidden.add_options()("input", po::value<std::string>(&input)->required(), "input trajectory");
    po::positional_options_description pos;
    pos.add("input", 1);
    po::variables_map vm;
    const std::string usage = usage_text(app);
    if (!creepkit::app::parse_command_line(argc, argv, app, usage, visible, pos, vm, common, &hidden)) return 0;
    creepkit::app::apply_threads(common.threads);
    if (format != "lammps-dump" && format != "extxyz" && format != "lammps-data")
      throw po::error("--format '" + format + "' is not lammps-dump, extxyz or lammps-data");
    if (format == "lammps-data" && vm["frames"].defaulted()) frames = "last";
    if (vm.count("analysis") != vm.count("interval")) throw po::error("--analysis and --interval go together");

    std::unique_ptr<io::TrajectoryReader> reader = io::open_trajectory(input, io::parse_trajectory_format(traj_format));
    std::vector<std::string> warnings = reader->warnings();
    const std::vector<std::int64_t> sel =
        frames == "last" ? std::vector<std::int64_t>{reader->n_frames() - 1} : select_frames(frames, *reader);
    const std::string shape = shape_name(*reader, warnings);
    const core::ConvexPolyhedron polyhedron = [&]() {
      try {
        return core::make_shape(shape, 1.0);
      } catch (const std::exception& e) {
        throw std::runtime_error(input + ": /parameters shape '" + shape + "': " + e.what());
      }
    }();

    if (format == "lammps-data") {
      if (sel.size() != 1 || sel.front() < 0)
        throw po::error("--format lammps-data writes one frame; --frames selects " + std::to_string(sel.size()));
      if (!analysis.empty()) throw po::error("--analysis does not go with --format lammps-data");
      const creepkit::app::exporter::FileFrame ff = creepkit::app::exporter::to_file_frame(reader->read_frame(sel[0]));
      std::string text;
      creepkit::app::exporter::append_lammps_data(
          text, ff, polyhedron,
          input + " frame " + std::to_string(sel[0]) + " (step " + std::to_string(ff.step) + ", time " +
              core::format_shortest(ff.time) + "), in the triangular gauge of its cell, shape " + shape);
      write_text(output, text);
      if (!common.quiet) {
        for (const auto& w : warnings) std::cerr << app << ": warning: " << w << "\n";
        std::cerr << app << ": wrote frame " << sel[0] << " of " << reader->n_grains() << " grains to " << output
                  << " (lammps-data)\n";
      }
      return 0;
    }

    creepkit::app::exporter::GrainColumns extra;
    const bool with_time = vm.count("no-time") == 0;
    io::AtomicFile file(output);
    std::FILE* fp = std::fopen(file.temp_path().c_str(), "w");
    if (!fp) throw std::runtime_error(output + ": cannot open for writing");
    bool ok = true;
    std::string text;
    try {
      for (std::int64_t k : sel) {
        const core::Frame frame = reader->read_frame(k);
        if (!analysis.empty() && extra.empty()) extra = read_grain_columns(analysis, interval, frame.id);
        const creepkit::app::exporter::FileFrame ff = creepkit::app::exporter::to_file_frame(frame);
        text.clear();
        if (format == "lammps-dump") creepkit::app::exporter::append_lammps_frame(text, ff, extra, with_time);
        else creepkit::app::exporter::append_extxyz_frame(text, ff, extra, shape);
        ok = ok && std::fwrite(text.data(), 1, text.size(), fp) == text.size();
      }
    } catch (...) {
      std::fclose(fp);
      throw;
    }
    if (std::fclose(fp) != 0 || !ok) throw std::runtime_error(output + ": write failed");
    file.commit();

    fs::path obj = shape_file.empty() ? fs::path(output).replace_extension("." + shape + ".obj") : fs::path(shape_file);
    write_text(obj, creepkit::app::exporter::shape_obj(polyhedron));
    if (!common.quiet) {
      for (const auto& w : warnings) std::cerr << app << ": warning: " << w << "\n";
      std::cerr << app << ": wrote " << sel.size() << " frames of " << reader->n_grains() << " grains to " << output
                << " (" << format << (extra.empty() ? std::string() : ", per-grain results of " + extra.interval)
                << ") and the shape to " << obj.string() << "\n";
    }
    return 0;
  });
}
