// creepkit-analyze: re-analyse a stored trajectory (creepkit H5MD, any H5MD 1.1 file, LAMMPS dumps) into
// every grain-scale and macroscopic quantity of the paper (docs/model.md §6–§7). See docs/file-format.md.
#include "analyze_job.hpp"
#include "cli.hpp"
#include "parse_numbers.hpp"

#include <iostream>

namespace po = boost::program_options;

int main(int argc, char** argv) {
  const std::string app = "creepkit-analyze";
  return creepkit::app::run_app(app, [&]() {
    creepkit::app::CommonOptions common;
    creepkit::app::AnalyzeOptions o;
    std::string input, output, csv, format = "auto", t_a, t_b, quat;
    po::options_description io_opts("Input and output");
    io_opts.add_options()                                                                               //
        ("output,o", po::value<std::string>(&output)->required(), "result file (HDF5), written under a temporary name and renamed")  //
        ("csv", po::value<std::string>(&csv), "also write pairs.csv, macro.csv, correlation.csv, pdf.csv into this directory")  //
        ("format", po::value<std::string>(&format)->default_value("auto"), "input format: auto | h5md | lammps")  //
        ("length-scale", po::value<double>(&o.reader.length_scale)->default_value(1.0),
         "multiply every input length by this [d_p per file length unit]")  //
        ("time-per-step", po::value<double>(&o.reader.time_per_step)->default_value(0.0),
         "time = step x this [t_0 per step]; 0 = the file's times")  //
        ("quat-columns", po::value<std::string>(&quat),
         "LAMMPS dumps: the four quaternion columns w,x,y,z by name (default: quatw.., d2_quat[1..4] or c_X[1..4])");
    po::options_description sel("Frame pairs [t_a, t_b]");
    sel.add_options()                                                                                  //
        ("pairs", po::value<std::string>(&o.plan.pairs)->default_value("consecutive"),
         "consecutive: (f0,f1),(f1,f2),...; reference: (K,f) for every frame f after K")  //
        ("reference", po::value<std::int64_t>(&o.plan.reference)->default_value(0), "K for --pairs reference (frame index)")  //
        ("frames", po::value<std::string>(&o.plan.frames)->default_value("all"),
         "frames to use: all | log | uniform | requested (creepkit frame kinds; the start frame is always in)")  //
        ("t-a", po::value<std::string>(&t_a), "interval start time [t_0] (nearest frame within 1e-9 relative, else an error)")  //
        ("t-b", po::value<std::string>(&t_b), "interval end times T1,T2,... [t_0], with --t-a");
    po::options_description ana("Analysis");
    ana.add_options()                                                                                    //
        ("neighbors", po::value<std::string>(&o.neighbors)->default_value("contacts"),
         "contacts: the contacts stored at t_a (the paper's definition); cutoff: all grains within --cutoff at t_a")  //
        ("cutoff", po::value<double>(&o.cutoff)->default_value(0.0), "neighbour cutoff [d_p], < w_min/2")  //
        ("correlation", po::value<std::string>(&o.correlation)->default_value("fft"),
         "C_gamma(r): fft (FFT grid + direct near field) | direct (exact pair sum, O(N^2)) | none")  //
        ("grid-spacing", po::value<double>(&o.grid_spacing)->default_value(0.125), "FFT grid spacing bound [d_p]")  //
        ("bin-width", po::value<double>(&o.bin_width)->default_value(0.25), "C(r) bin width [d_p]")  //
        ("r-direct", po::value<double>(&o.r_direct)->default_value(4.0),
         "below this, C(r) by the exact direct pair sum [d_p]; keep >= 2 x neighbour range + 0.5 (docs/model.md §7.5)")  //
        ("rmax", po::value<double>(&o.r_max)->default_value(0.0),
         "C(r) range [d_p]; 0 = the smallest w_min/2 over the analysed pairs")  //
        ("pdf-bins", po::value<int>(&o.pdf_bins)->default_value(60), "histogram bins of eps_xx over [m-5s, m+5s]")  //
        ("no-tensors", "do not write the per-grain 3x3 tensors /grains/F and /grains/strain");
    po::options_description visible;
    visible.add(io_opts).add(sel).add(ana);
    po::options_description general("General");
    creepkit::app::add_common_options(general, common);
    visible.add(general);
    po::options_description hidden;
    hidden.add_options()("input", po::value<std::string>(&input)->required(), "input trajectory");
    po::positional_options_description pos;
    pos.add("input", 1);
    po::variables_map vm;
    const std::string usage =
        app + " INPUT -o OUTPUT.h5 [options]\n\n"
              "Re-analyses a stored trajectory (creepkit H5MD, any H5MD 1.1 file, LAMMPS text dump) into the\n"
              "per-grain affine maps F_i, non-affine D2_i, local strains, their statistics (alpha, PDFs with\n"
              "Gaussian fits), the strain autocorrelation C_gamma(r) with xi, mean rates and the macroscopic\n"
              "strain of the cell. Lengths in d_p, times in t_0 (or the file's units times the scale options).\n"
              "Note: S(t) (/stats/S) is only meaningful on uniformly spaced consecutive pairs; it is written\n"
              "only for those (e.g. --frames uniform --pairs consecutive).";
    if (!creepkit::app::parse_command_line(argc, argv, app, usage, visible, pos, vm, common, &hidden)) return 0;
    creepkit::app::apply_threads(common.threads);
    o.input = input;
    o.output = output;
    if (!csv.empty()) o.csv_dir = csv;
    o.format = creepkit::io::parse_trajectory_format(format);
    o.tensors = vm.count("no-tensors") == 0;
    o.quiet = common.quiet;
    if (!quat.empty()) {
      o.reader.quat_columns.clear();
      std::size_t p = 0;
      while (true) {
        const std::size_t e = quat.find(',', p);
        o.reader.quat_columns.push_back(quat.substr(p, e == std::string::npos ? std::string::npos : e - p));
        if (e == std::string::npos) break;
        p = e + 1;
      }
      if (o.reader.quat_columns.size() != 4) throw po::error("--quat-columns needs four comma-separated names");
    }
    if (!t_a.empty()) o.plan.t_a = creepkit::app::parse_number_list(t_a, "--t-a", 1)[0];
    if (!t_b.empty()) o.plan.t_b = creepkit::app::parse_number_list(t_b, "--t-b");
    o.command_line = creepkit::app::command_line(argc, argv);
    const creepkit::app::AnalyzeSummary s = creepkit::app::run_analyze(o);
    if (!o.quiet) {
      for (const auto& w : s.warnings) std::cerr << app << ": warning: " << w << "\n";
      std::cerr << app << ": " << s.n_pairs << " frame pairs of " << s.n_grains << " grains (" << s.n_frames
                << " frames); mean invalid fits per pair " << s.mean_invalid << "; wrote " << o.output.string()
                << (o.csv_dir ? " and CSV tables in " + o.csv_dir->string() : std::string()) << "\n";
    }
    return 0;
  });
}
