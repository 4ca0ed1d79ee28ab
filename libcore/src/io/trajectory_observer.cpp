#include "creepkit/io/trajectory_observer.hpp"

#include "creepkit/io/checkpoint.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace creepkit::io {
namespace {

using nlohmann::json;

Eigen::Matrix3d mat9(const std::vector<double>& v) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = v[static_cast<std::size_t>(3 * r + c)];
  return m;
}

std::vector<double> vec9(const Eigen::Matrix3d& m) {
  std::vector<double> v;
  v.reserve(9);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) v.push_back(m(r, c));
  return v;
}

json series_json(const std::vector<TrajectoryObserver::SeriesEntry>& v) {
  json a = json::array();
  for (const auto& e : v) a.push_back({{"name", e.name}, {"unit", e.unit}, {"step", e.step}, {"time", e.time}, {"value", e.value}});
  return a;
}

}  // namespace

H5mdLayout creep_trajectory_layout(std::int64_t n_grains) {
  H5mdLayout layout;
  layout.n_grains = n_grains;
  layout.orientation = true;
  layout.image = true;
  layout.contacts = true;
  for (const core::ObservableInfo& o : core::creep_frame_observables()) layout.observables.push_back({o.name, o.unit, o.tensor});
  return layout;
}

TrajectoryObserver::TrajectoryObserver(Config config, std::optional<DurableTrajectoryWriter> writer)
    : config_(std::move(config)), writer_(std::move(writer)) {}

std::unique_ptr<TrajectoryObserver> TrajectoryObserver::create(const Config& config) {
  return std::make_unique<TrajectoryObserver>(config);
}

DurableTrajectoryWriter& TrajectoryObserver::writer() {
  if (!writer_) throw std::logic_error(config_.trajectory.string() + ": trajectory observer used before on_start");
  return *writer_;
}

void TrajectoryObserver::on_start(const core::RunInfo& info) {
  if (writer_) {
    if (writer_->layout().n_grains != info.n_grains)
      throw std::invalid_argument(config_.trajectory.string() + ": trajectory has " + std::to_string(writer_->layout().n_grains) +
                                  " grains, the run " + std::to_string(info.n_grains));
    return;  // resumed
  }
  writer_.emplace(DurableTrajectoryWriter::create(config_.trajectory, creep_trajectory_layout(info.n_grains), config_.parameters, config_.writer));
}

std::unique_ptr<TrajectoryObserver> TrajectoryObserver::resume(const Config& config, core::ResumePoint& point) {
  const Checkpoint ck = read_checkpoint(config.checkpoint);
  require_same_options(ck, config.run_options, config.checkpoint);
  DurableTrajectoryWriter w = DurableTrajectoryWriter::open_append(config.trajectory, config.writer);
  if (w.n_frames() < ck.n_frames)
    throw std::runtime_error(config.trajectory.string() + ": has " + std::to_string(w.n_frames()) +
                             " frames, the checkpoint needs " + std::to_string(ck.n_frames));
  w.truncate_to_frames(ck.n_frames);
  auto obs = std::make_unique<TrajectoryObserver>(config, std::optional<DurableTrajectoryWriter>(std::move(w)));
  if (ck.extra.contains("last_frame_step")) obs->last_frame_step_ = ck.extra["last_frame_step"].get<std::int64_t>();
  if (ck.extra.contains("pending_series"))
    for (const auto& e : ck.extra.at("pending_series")) {
      SeriesEntry s{e.at("name"), e.at("unit"), e.at("step"), e.at("time"), e.at("value").get<std::vector<double>>()};
      if (s.value.size() != 1 && s.value.size() != 9)
        throw std::runtime_error(config.checkpoint.string() + ": /extra: pending series entry " + s.name + " has " +
                                 std::to_string(s.value.size()) + " values, expected 1 or 9");
      obs->append_entry(s);
      obs->pending_.push_back(std::move(s));
    }
  obs->writer_->flush();
  point.state = ck.state;
  point.n_frames = ck.n_frames;
  point.n_series = ck.n_series;
  return obs;
}

void TrajectoryObserver::append_entry(const SeriesEntry& s) {
  if (s.name == "h")
    writer().append_macro(s.step, s.time, core::Cell::from_h(mat9(s.value)));
  else if (s.value.size() == 9)
    writer().append_series(s.name, s.unit, s.step, s.time, mat9(s.value));
  else
    writer().append_series(s.name, s.unit, s.step, s.time, s.value[0]);
}

void TrajectoryObserver::on_frame(const core::FrameSample& sample) {
  writer().append(sample.frame, sample.observables);
  pending_.clear();
  last_frame_step_ = sample.frame.step;
}

void TrajectoryObserver::on_sample(const core::MacroSample& m) {
  const std::int64_t step = m.step;
  const double t = m.time;
  const std::vector<SeriesEntry> entries = {{"h", "d_p", step, t, vec9(m.cell.h())},
                                            {"sigma_int", "Y", step, t, vec9(m.sigma_int)},
                                            {"pressure_internal", "Y", step, t, {m.pressure_internal}},
                                            {"energy", "Y d_p^3", step, t, {m.energy}},
                                            {"enthalpy_applied", "Y d_p^3", step, t, {m.enthalpy_applied}},
                                            {"gamma", "", step, t, {m.strain.gamma}},
                                            {"eps_v", "", step, t, {m.strain.eps_v}},
                                            {"eps_xx", "", step, t, {m.strain.eps_xx}},
                                            {"eps_transverse", "", step, t, {m.strain.eps_transverse}},
                                            {"z", "", step, t, {m.z}}};
  for (const SeriesEntry& s : entries) {
    if (s.name == "h")
      writer().append_macro(s.step, s.time, m.cell);  // the cell itself (bitwise h), not a rebuilt one
    else
      append_entry(s);
    if (s.step > last_frame_step_) pending_.push_back(s);  // else truncate_to_frames keeps it
  }
}

void TrajectoryObserver::on_checkpoint(const core::CheckpointInfo& info) {
  writer().flush();
  if (writer().n_frames() != info.point->n_frames)
    throw std::logic_error(config_.trajectory.string() + ": checkpoint for " + std::to_string(info.point->n_frames) +
                           " frames, the trajectory has " + std::to_string(writer().n_frames()));
  Checkpoint ck;
  ck.state = info.point->state;
  ck.n_frames = info.point->n_frames;
  ck.n_series = info.point->n_series;
  ck.options = config_.run_options;
  ck.extra = {{"pending_series", series_json(pending_)}, {"last_frame_step", last_frame_step_}, {"neighbor_skin", info.skin}};
  write_checkpoint(config_.checkpoint, ck);
}

void TrajectoryObserver::on_finish(const core::RunSummary& summary) {
  if (summary.completed) writer().close();
}

}  // namespace creepkit::io
