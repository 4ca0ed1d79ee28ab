// creepkit-fit: fits the creep law (the paper's Eq. 3, docs/model.md §7.8) and S = a γ + b (§7.9) to creepkit-analyze
// outputs, per run and per group of runs with the same (P, σ_ext). See docs/fit-and-export.md.
#include "cli.hpp"
#include "fit_job.hpp"

#include "creepkit/io/atomic_file.hpp"

#include <fstream>
#include <iostream>

namespace po = boost::program_options;

int main(int argc, char** argv) {
  const std::string app = "creepkit-fit";
  return creepkit::app::run_app(app, [&]() {
    creepkit::app::CommonOptions common;
    creepkit::app::fit::FitOptions o;
    std::vector<std::string> inputs;
    std::string output, csv;
    po::options_description opts("Fit");
    opts.add_options()                                                                                   //
        ("output,o", po::value<std::string>(&output)->required(),
         "fit results (JSON), written under a temporary name and renamed")                               //
        ("csv", po::value<std::string>(&csv), "also write a CSV table: one row per run, then one per group")  //
        ("s-from-tau1", po::value<double>(&o.s_from_tau1)->default_value(2.0),
         "fit S = a gamma + b over t >= this x tau_1 [tau_1]")                                           //
        ("tau1", po::value<double>(),
         "tau_1 of that window [t_0], the same for every run and group (a study's time unit); default: the "
         "fitted tau_1 of the same run or group")                                                         //
        ("label", po::value<std::string>(&o.label)->default_value(""), "a name stored in the JSON")  //
        ("allow-unconverged",
         "exit 0 even if a creep-law fit did not converge (results are written in every case, with "
         "\"converged\": false)");
    po::options_description general("General");
    creepkit::app::add_common_options(general, common);
    po::options_description visible;
    visible.add(opts).add(general);
    po::options_description hidden;
    hidden.add_options()("input", po::value<std::vector<std::string>>(&inputs)->required(), "analysis files");
    po::positional_options_description pos;
    pos.add("input", -1);
    po::variables_map vm;
    const std::string usage =
        app + " ANALYSIS.h5 [ANALYSIS.h5 ...] -o FIT.json [--csv FIT.csv] [options]\n\n"
              "Fits gamma(t) = gamma_0 (1 - exp(-t/tau_1)) + gamma_1 ln(t/tau_2 + 1) (natural log) to /macro/gamma\n"
              "on the log-spaced frames of creepkit-analyze outputs, and S = a gamma + b to /stats/S on the\n"
              "uniform pairs with t >= (--s-from-tau1) tau_1 (--tau1, else the fitted one). Times in t_0, S in d_p^2, P and sigma_ext in Y\n"
              "(read from each file's /parameters/trajectory). Runs with the same (P, sigma_ext) form a group:\n"
              "its seed-mean curves (gamma on a common log grid of t, S on common uniform times) are fitted, and\n"
              "the seed-to-seed spread (std of the per-run parameters) is reported. A fit that does not converge\n"
              "is still written (\"converged\": false), then the program exits 1 unless --allow-unconverged.";
    if (!creepkit::app::parse_command_line(argc, argv, app, usage, visible, pos, vm, common, &hidden)) return 0;
    if (!(o.s_from_tau1 >= 0.0)) throw po::error("--s-from-tau1 must be >= 0");
    if (vm.count("tau1")) {
      o.tau1 = vm["tau1"].as<double>();
      if (!(*o.tau1 > 0.0 && std::isfinite(*o.tau1))) throw po::error("--tau1 must be finite and > 0 [t_0]");
    }
    creepkit::app::apply_threads(common.threads);
    for (const auto& in : inputs) o.inputs.emplace_back(in);
    const creepkit::app::fit::FitOutput out = creepkit::app::fit::run_fit(o);
    const nlohmann::json doc = creepkit::app::fit::to_json(out, o, creepkit::app::command_line(argc, argv));
    {
      creepkit::io::AtomicFile file(output);
      {
        std::ofstream f(file.temp_path());
        f << doc.dump(2) << "\n";
        f.close();
        if (!f) throw std::runtime_error(output + ": write failed");
      }
      file.commit();
    }
    if (!csv.empty()) creepkit::app::fit::write_csv(csv, out);
    if (!common.quiet) {
      for (const auto& w : out.warnings) std::cerr << app << ": warning: " << w << "\n";
      std::cerr << app << ": " << out.runs.size() << " runs in " << out.groups.size() << " groups; wrote " << output
                << (csv.empty() ? std::string() : " and " + csv) << "\n";
    }
    if (!out.all_converged) {
      std::string which;
      auto add = [&](const std::string& s) {
        if (!which.empty()) which += ", ";
        which += s;
      };
      for (const auto& r : out.runs)
        if (!r.creep.fit.converged) add(r.data.input.string());
      for (const auto& g : out.groups)
        if (g.runs.size() > 1 && !g.creep.fit.converged) add("the seed mean of " + std::to_string(g.runs.size()) + " runs");
      if (vm.count("allow-unconverged")) {
        if (!common.quiet) std::cerr << app << ": warning: creep-law fit did not converge: " << which << "\n";
      } else {
        throw std::runtime_error("creep-law fit did not converge (" + which + "); results written to " + output +
                                 " with \"converged\": false (--allow-unconverged to exit 0)");
      }
    }
    return 0;
  });
}
