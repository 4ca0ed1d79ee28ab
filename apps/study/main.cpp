// creepkit-study: a whole study (jam → pilot → τ_1 → creep → analyze → fit → summary) described in one INI
// file (docs/study.md). Independent steps run in parallel up to --jobs; finished steps are skipped, an
// interrupted creep run resumes from its checkpoint.
#include "cli.hpp"
#include "study_config.hpp"
#include "study_pipeline.hpp"

#include <unistd.h>

#include <algorithm>
#include <iostream>
#include <optional>
#include <set>
#include <string>

namespace po = boost::program_options;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  const std::string app = "creepkit-study";
  return creepkit::app::run_app(app, [&]() {
    creepkit::app::CommonOptions common;
    std::string config, outdir, bin_dir;
    std::vector<std::string> only;
    int jobs = 0;
    bool dry = false, summary_only = false;
    po::options_description desc("Options");
    desc.add_options()                                                                                   //
        ("output,o", po::value<std::string>(&outdir), "output directory OUTDIR (default: [study] output of the file)")  //
        ("jobs,j", po::value<int>(&jobs)->default_value(0), "child processes at a time (0 = [study] jobs, else 1)")  //
        ("dry-run,n", po::bool_switch(&dry), "print every step with its command and whether it would run, skip or resume, and the cost")  //
        ("summary-only", po::bool_switch(&summary_only), "start nothing: write OUTDIR/summary.csv and summary.json from the outputs that exist (unfinished runs with the t/tau_1 they reached)")  //
        ("only", po::value<std::vector<std::string>>(&only)->composing(),
         "run only this group, or with GROUP/RUN only this run of it, with its packing's jam and the group's tau_1 "
         "but no group fit (repeatable; run names as --dry-run prints them)")  //
        ("bin-dir", po::value<std::string>(&bin_dir), "where creepkit-jam/-creep/-analyze/-fit are (default: beside this program)");
    creepkit::app::add_common_options(desc, common,
                                      "OpenMP threads of every child (0 = [study] threads); results do not depend on it");
    po::options_description hidden;
    hidden.add_options()("study-file", po::value<std::string>(&config)->required(), "study INI file");
    po::positional_options_description pos;
    pos.add("study-file", 1);
    po::variables_map vm;
    const std::string usage =
        app + " STUDY.ini [-o OUTDIR] [--jobs J] [--threads T] [--dry-run | --summary-only] [--only GROUP[/RUN]]\n\n"
              "Runs a study described in one INI file (docs/study.md): per group jam (seeds) or the given packings,\n"
              "a pilot creep run at the smallest sigma_ext whose creep-law fit gives tau_1 (OUTDIR/GROUP/tau1.json;\n"
              "D_c lowered if tau_1 > max_steps_per_tau1 dt), every creep run with its times converted from tau_1 to\n"
              "t_0, three analyses per run (log-spaced consecutive, uniform consecutive, t_a -> t_b intervals), the\n"
              "group fit, and OUTDIR/summary.csv + summary.json. Steps whose outputs are complete and not older\n"
              "than their inputs are skipped; an interrupted creep run is resumed. Child output: OUTDIR/logs/.\n"
              "--threads T is passed to every child (0 = [study] threads).";
    if (!creepkit::app::parse_command_line(argc, argv, app, usage, desc, pos, vm, common, &hidden)) return 0;
    creepkit::study::StudyConfig cfg = creepkit::study::parse_study_config(config);
    creepkit::study::StudyOptions o;
    o.outdir = !outdir.empty() ? fs::absolute(outdir).lexically_normal() : cfg.output;
    if (o.outdir.empty()) throw po::error("no output directory: give -o OUTDIR or [study] output = DIR in " + config);
    if (!bin_dir.empty()) o.bin_dir = fs::absolute(bin_dir);
    else if (!cfg.bin_dir.empty()) o.bin_dir = cfg.bin_dir;
    else o.bin_dir = fs::read_symlink("/proc/self/exe").parent_path();
    o.jobs = jobs > 0 ? jobs : cfg.jobs;
    o.threads = common.threads > 0 ? common.threads : cfg.threads;
    o.dry_run = dry;
    o.summary_only = summary_only;
    if (dry && summary_only) throw po::error("--dry-run and --summary-only exclude each other");
    o.quiet = common.quiet;
    std::set<std::string> whole;
    for (const std::string& s : only)
      for (const std::string& name : creepkit::study::detail::split(s, ',')) {
        const std::size_t slash = name.find('/');
        const std::string group = name.substr(0, slash);
        if (std::find(o.only.begin(), o.only.end(), group) == o.only.end()) o.only.push_back(group);
        if (slash == std::string::npos) whole.insert(group);
        else if (slash + 1 == name.size()) throw po::error("--only " + name + ": no run name after the '/'");
        else o.only_runs[group].insert(name.substr(slash + 1));
      }
    for (const std::string& g : whole) o.only_runs.erase(g);  // a group named whole runs whole
    if (!dry && !summary_only) {
      std::vector<std::string> apps = {"creepkit-jam", "creepkit-creep", "creepkit-analyze"};
      bool needs_fit = false;
      for (const auto& g : cfg.groups)
        needs_fit = needs_fit || (g.stage != creepkit::study::GroupStage::kJam &&
                                  (o.only.empty() || std::find(o.only.begin(), o.only.end(), g.name) != o.only.end()));
      if (needs_fit) apps.push_back("creepkit-fit");
      for (const std::string& a : apps)
        if (::access((o.bin_dir / a).c_str(), X_OK) != 0)
          throw std::runtime_error((o.bin_dir / a).string() + ": not found or not executable (build it, or give --bin-dir)");
    }
    std::optional<creepkit::study::Study> study;
    try {
      study.emplace(std::move(cfg), o);
    } catch (const std::invalid_argument& e) {
      // an --only that names no group or run of the file is a usage error (exit 2); the file's own errors are not
      if (std::string(e.what()).rfind("--only ", 0) == 0) throw po::error(e.what());
      throw;
    }
    study->run(std::cout);
    return 0;
  });
}
