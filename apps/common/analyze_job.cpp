#include "analyze_job.hpp"

#include "creepkit/analysis/trajectory_analysis.hpp"
#include "creepkit/io/analysis_result_writer.hpp"
#include "creepkit/version.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdio>
#include <optional>
#include <stdexcept>

namespace creepkit::app {
namespace {

class Progress {
 public:
  Progress(bool enabled, std::int64_t total) : enabled_(enabled && ::isatty(2)), total_(total) {}
  void update(std::int64_t done) {
    if (!enabled_) return;
    std::fprintf(stderr, "\rcreepkit-analyze: pair %lld/%lld", static_cast<long long>(done),
                 static_cast<long long>(total_));
    std::fflush(stderr);
  }
  ~Progress() {
    if (enabled_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  std::int64_t total_;
};

// The options as the analysis takes them; a bad value is reported by its command-line flag.
analysis::TrajectoryAnalysisOptions analysis_options(const AnalyzeOptions& o) {
  const std::optional<analysis::NeighborSource> neighbors = analysis::neighbor_source_from(o.neighbors);
  if (!neighbors) throw std::invalid_argument("--neighbors " + o.neighbors + ": must be contacts or cutoff");
  if (o.neighbors == "cutoff" && !(o.cutoff > 0.0))
    throw std::invalid_argument("--neighbors cutoff needs --cutoff R > 0 [d_p]");
  const std::optional<analysis::CorrelationEstimator> correlation = analysis::correlation_estimator_from(o.correlation);
  if (!correlation) throw std::invalid_argument("--correlation " + o.correlation + ": must be fft, direct or none");
  if (!(o.bin_width > 0.0)) throw std::invalid_argument("--bin-width must be > 0 [d_p]");
  if (!(o.grid_spacing > 0.0)) throw std::invalid_argument("--grid-spacing must be > 0 [d_p]");
  if (o.r_direct < 0.0) throw std::invalid_argument("--r-direct must be >= 0 [d_p]");
  if (o.r_max < 0.0) throw std::invalid_argument("--rmax must be >= 0 [d_p] (0 = automatic)");
  if (o.pdf_bins < 3) throw std::invalid_argument("--pdf-bins must be >= 3");
  analysis::TrajectoryAnalysisOptions a;
  a.neighbors = *neighbors;
  a.cutoff = o.cutoff;
  a.correlation = *correlation;
  a.grid_spacing = o.grid_spacing;
  a.bin_width = o.bin_width;
  a.r_direct = o.r_direct;
  a.r_max = o.r_max;
  a.pdf_bins = o.pdf_bins;
  a.tensors = o.tensors;
  return a;
}

nlohmann::json provenance(const AnalyzeOptions& o, const io::TrajectoryReader& reader,
                          const std::vector<std::string>& warnings) {
  return {{"creepkit_version", kVersion},
          {"git_commit", kGitCommit},
          {"command_line", o.command_line},
          {"input", o.input.string()},
          {"neighbors", o.neighbors},
          {"cutoff", o.cutoff},
          {"pairs", o.plan.t_a ? "times" : o.plan.pairs},
          {"frames", o.plan.frames},
          {"reference", o.plan.reference},
          {"correlation", o.correlation},
          {"grid_spacing", o.grid_spacing},
          {"bin_width", o.bin_width},
          {"r_direct", o.r_direct},
          {"r_max", o.r_max},
          {"pdf_bins", o.pdf_bins},
          {"length_scale", o.reader.length_scale},
          {"time_per_step", o.reader.time_per_step},
          {"unwrapped_by_minimum_image", reader.unwrapped_by_minimum_image()},
          {"warnings", warnings}};
}

}  // namespace

AnalyzeSummary run_analyze(const AnalyzeOptions& o) {
  analysis::TrajectoryAnalysisOptions options = analysis_options(o);
  auto reader = io::open_trajectory(o.input, o.format, o.reader);
  AnalyzeSummary summary;
  summary.warnings = reader->warnings();
  summary.n_frames = reader->n_frames();
  summary.n_grains = reader->n_grains();
  const std::vector<double> times = reader->times();
  const std::vector<std::uint8_t> kinds = reader->kinds();
  std::vector<analysis::FramePair> pairs;
  try {
    pairs = analysis::plan_pairs(o.plan, times, kinds);
  } catch (const std::invalid_argument& e) {  // name the file whose frames the request does not match
    throw std::invalid_argument(o.input.string() + ": " + e.what());
  }
  summary.n_pairs = static_cast<std::int64_t>(pairs.size());
  options.uniform_consecutive = !o.plan.t_a && o.plan.pairs == "consecutive" && analysis::uniformly_spaced(pairs, times);
  if (o.neighbors == "contacts" && !reader->has_contacts())
    throw std::runtime_error(o.input.string() + ": the trajectory stores no contacts; use --neighbors cutoff --cutoff R");

  analysis::TrajectoryAnalysis job(pairs, options);
  io::AnalysisResultWriter out(o.output, summary.n_grains, o.tensors,
                               std::string(io::kSNotComputedNote) +
                                   " (--pairs consecutive over equally spaced frames, e.g. --frames uniform)");
  Progress progress(!o.quiet, summary.n_pairs);
  const auto sink = [&out](const analysis::PairRow&, const analysis::AffineFitResult& fit) { out.append_grains(fit); };
  for (std::int64_t k = 0; k < summary.n_frames; ++k) {
    core::Frame frame = reader->read_frame(k);
    try {
      job.add_frame(std::move(frame), sink);
    } catch (const std::runtime_error& e) {  // "frames a -> b: ..." of this file
      throw std::runtime_error(o.input.string() + ": " + e.what());
    }
    progress.update(job.pairs_done());
  }
  const analysis::TrajectoryAnalysisResult result = job.finish();
  summary.warnings.insert(summary.warnings.end(), result.warnings.begin(), result.warnings.end());
  summary.mean_invalid = result.mean_invalid;
  out.finish(result, kinds, provenance(o, *reader, summary.warnings), reader->parameters());
  if (o.csv_dir) io::write_analysis_csv(*o.csv_dir, result);  // derived from the result file's rows
  return summary;
}

}  // namespace creepkit::app
