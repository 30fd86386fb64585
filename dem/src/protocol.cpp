// Stage driver for pour, settle, wall motion and relaxation (see protocol.hpp).
#include "siloscope/dem/protocol.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "siloscope/dem/run_file.hpp"

namespace siloscope::dem {

namespace {
WallKind moving_wall(const Scenario& s) {
  return s.motion_wall == "floor" ? WallKind::kFloor : WallKind::kCylinder;
}

// Refused before the engine's arrays are made for it.
const Scenario& fitting_in_memory(const Scenario& s) {
  require_memory(s, available_memory());
  return s;
}

// A packing fixes the beads and the silo they lie in; a scenario stating other values would run
// the packing's geometry under the scenario's numbers (its /parameters, its log, its analysis).
void require_packing_matches(const Scenario& s, const SimulationState& state) {
  const std::string& path = s.initial_packing;
  auto mismatch = [&](const std::string& key, double scenario_value, double packing_value,
                      const std::string& how) {
    std::ostringstream msg;
    msg.precision(10);
    msg << key << " = " << scenario_value << " but initial.packing " << path << " has "
        << packing_value << how << "; set " << key << " = " << packing_value
        << " to match it, or use a packing made with " << key << " = " << scenario_value;
    throw ScenarioError(msg.str());
  };
  const Particles& p = state.particles;
  if (p.size() != static_cast<std::size_t>(s.particle_count))
    mismatch("particles.count", double(s.particle_count), double(p.size()), " beads");
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::abs(2.0 * p.radius[i] - s.diameter) > 1e-9 * s.diameter)
      mismatch("particles.diameter", s.diameter, 2.0 * p.radius[i],
               " (bead " + std::to_string(i) + ")");
  if (const std::optional<double> recorded = recorded_silo_radius(path)) {
    if (std::abs(*recorded - s.silo_radius) > 1e-9 * s.silo_radius)
      mismatch("silo.radius", s.silo_radius, *recorded, " recorded");
    return;
  }
  // A packing that records no radius: its beads must fill this cylinder (the outermost touches
  // the wall in a settled packing, overlapping it by far less than a tenth of a diameter).
  double extent = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    extent = std::max(extent, std::hypot(p.position[i].x(), p.position[i].y()) + p.radius[i]);
  if (extent > s.silo_radius + 0.1 * s.diameter || extent < s.silo_radius - s.diameter)
    mismatch("silo.radius", s.silo_radius, extent, " as the outermost bead's reach");
}
}  // namespace

Protocol::Protocol(const Scenario& scenario, ProtocolStart start)
    : scenario_(fitting_in_memory(scenario)),
      sim_(scenario.simulation_settings()),
      pourer_(scenario) {
  if (start == ProtocolStart::kFresh && !scenario_.initial_packing.empty()) {
    // Start from the final state of an earlier run: its beads, contacts and histories, with this
    // scenario's friction and walls at rest (the paper's series start from one packing).
    SimulationState state = read_final_state(scenario_.initial_packing);
    require_packing_matches(scenario_, state);
    for (Vec3& v : state.wall_velocity) v.setZero();
    sim_.restore(state);
    pourer_.set_target(0);
    position_.stage = 1;
    position_.stage_start_step = sim_.step_index();
    stages_.push_back({std::string(to_string(Stage::pour)), sim_.step_index(), sim_.time(),
                       "from packing " + scenario_.initial_packing});
  }
  // Slabs from the floor to well above the column expected at volume fraction 0.6.
  const double bead = bead_volume(scenario_.diameter);
  const double column = scenario_.particle_count * bead /
                        (0.6 * M_PI * scenario_.silo_radius * scenario_.silo_radius);
  slabs_.z0 = 0.0;
  slabs_.dz = scenario_.slab_thickness;
  slabs_.count = static_cast<int>(std::ceil((1.3 * column + 3.0 * scenario_.diameter) / slabs_.dz));
}

ProtocolPosition Protocol::position() const {
  ProtocolPosition p = position_;
  p.inserted = pourer_.inserted();
  p.rng_state = pourer_.rng_state();
  return p;
}

void Protocol::restore(const SimulationState& state, const ProtocolPosition& position,
                       std::vector<StageRecord> stages, std::vector<Sample> samples,
                       std::vector<Frame> frames, std::vector<std::size_t> batch_samples) {
  batch_samples_ = std::move(batch_samples);
  sim_.restore(state);
  position_ = position;
  pourer_.restore(position.inserted, position.rng_state);
  stages_ = std::move(stages);
  samples_ = std::move(samples);
  for (const Frame& f : frames) frames_->append(f.step, f.time, f.particles);
}

double Protocol::mean_kinetic_energy() const {
  const auto n = sim_.particles().size();
  return n ? sim_.kinetic_energy() / static_cast<double>(n) : 0.0;
}

namespace {

// Adds the wall time of its scope to `total`: what measuring and writing cost, kept apart from
// the stepping so that a rate can be quoted for the stepping alone.
class ScopeTimer {
 public:
  explicit ScopeTimer(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~ScopeTimer() {
    total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  ScopeTimer(const ScopeTimer&) = delete;
  ScopeTimer& operator=(const ScopeTimer&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

std::int64_t Protocol::steps_of(double duration) const {
  return std::llround(duration / scenario_.dt);
}

void Protocol::sample() {
  const ScopeTimer timer(output_seconds_);
  if (!samples_.empty() && samples_.back().step == sim_.step_index() &&
      samples_.back().stage == position_.stage)
    return;
  Sample s;
  s.step = sim_.step_index();
  s.time = sim_.time();
  s.stage = position_.stage;
  s.particles = static_cast<std::int64_t>(sim_.particles().size());
  s.kinetic_energy_per_bead = mean_kinetic_energy();
  s.apparent_mass = apparent_mass(sim_);
  double mass = 0.0;
  for (double m : sim_.particles().mass) mass += m;
  s.filling_mass = mass;
  s.cylinder_force_z = sim_.wall_load(WallKind::kCylinder).force.z();
  const ContactStatistics st = contact_statistics(sim_);
  s.pair_coulomb_share = st.pair_share();
  s.wall_coulomb_share = st.wall_share();
  s.coordination = st.coordination;
  s.wall_velocity = sim_.wall(moving_wall(scenario_)).velocity.z();
  s.floor_coulomb_share = st.floor_contacts ? double(st.floor_at_limit) / st.floor_contacts : 0.0;
  s.pair_histogram = st.pair_histogram;
  s.wall_histogram = st.wall_histogram;
  s.profile = measure_slabs(sim_, slabs_);
  std::vector<double> centres;
  for (int k = 0; k < slabs_.count; ++k) centres.push_back(slabs_.z0 + (k + 0.5) * slabs_.dz);
  const CoarseGrainedProfile cg = coarse_grain(sim_, centres, scenario_.cg_width);
  s.sigma_zz_cg = cg.sigma_zz;
  s.volume_fraction_cg = cg.volume_fraction;
  const MomentumBalance mb = momentum_balance(s.profile, slabs_, scenario_.silo_radius,
                                              scenario_.gravity, scenario_.diameter, scenario_.mass,
                                              -sim_.wall_load(WallKind::kFloor).force.z());
  s.momentum_residual = mb.rms_relative;
  s.floor_stress_force = mb.floor_stress_force;
  s.floor_stress_profile = mb.floor_stress_profile;
  samples_.push_back(std::move(s));
}

void Protocol::end_stage(const std::string& why) {
  sample();
  stages_.push_back(
      {std::string(to_string(kStages.at(position_.stage))), sim_.step_index(), sim_.time(), why});
  ++position_.stage;
  position_.stage_start_step = sim_.step_index();
}

bool Protocol::advance_to(std::int64_t end_step, const std::string& stage,
                          const ProgressCallback& progress, const std::function<bool()>& stop_early) {
  const std::int64_t check = std::max<std::int64_t>(1, steps_of(scenario_.settle_check_interval));
  const std::int64_t sample_every = std::max<std::int64_t>(1, steps_of(scenario_.output_interval));
  const std::int64_t frame_every =
      scenario_.frame_interval > 0 ? std::max<std::int64_t>(1, steps_of(scenario_.frame_interval)) : 0;
  const std::int64_t checkpoint_every =
      checkpoint_interval_ > 0 ? std::max<std::int64_t>(1, steps_of(checkpoint_interval_)) : 0;
  const std::int64_t start = sim_.step_index();
  // The next step at which something looks at the state: a multiple of `every`, or never (0).
  const auto next_multiple = [](std::int64_t now, std::int64_t every) {
    return every > 0 ? (now / every + 1) * every : std::numeric_limits<std::int64_t>::max();
  };
  while (sim_.step_index() < end_step) {
    // The steps up to it go as one run (Simulation::run: the same bits, faster).
    const std::int64_t now = sim_.step_index();
    const std::int64_t since_stage = now - position_.stage_start_step;
    const std::int64_t next = std::min({end_step, next_multiple(now, sample_every),
                                        next_multiple(now, frame_every),
                                        position_.stage_start_step + next_multiple(since_stage, check)});
    sim_.run(next - now);
    const std::int64_t step = sim_.step_index();
    if (step % sample_every == 0) sample();
    if (frame_every && step % frame_every == 0) {
      const ScopeTimer timer(output_seconds_);
      frames_->append(step, sim_.time(), sim_.particles());
    }
    if ((step - position_.stage_start_step) % check != 0) continue;
    if (progress) {
      std::ostringstream status;
      status.precision(3);
      status << "N=" << sim_.particles().size() << " KE/N=" << mean_kinetic_energy();
      // While pouring, progress is the share of beads inserted (a chunk's own end means nothing).
      const double fraction =
          position_.stage == 0 && pourer_.target() > 0
              ? double(pourer_.inserted()) / double(pourer_.target())
              : (end_step > start ? double(step - start) / double(end_step - start) : 1.0);
      progress(stage, fraction, sim_, status.str());
    }
    if (stop_early && stop_early()) return true;
    const bool stop = (stop_flag_ && stop_flag_->load()) || (stop_time_ >= 0 && sim_.time() >= stop_time_);
    if (checkpoint_writer_ && (stop || (checkpoint_every && step % checkpoint_every == 0))) {
      const ScopeTimer timer(output_seconds_);
      checkpoint_writer_(*this);
    }
    if (stop) throw Interrupted("stopped at t = " + std::to_string(sim_.time()) + " tau");
  }
  return false;
}

void Protocol::pour_continuously(const ProgressCallback& progress) {
  // A batch whenever the insertion region is clear, until every bead is in and clear.
  const double fall = std::sqrt(2.0 * scenario_.pour_z_top / std::max(scenario_.gravity, 1e-12));
  const double budget = scenario_.settle_max_time +
                        4.0 * fall * (1.0 + double(pourer_.target()) / pourer_.batch_size());
  const std::int64_t check = std::max<std::int64_t>(1, steps_of(scenario_.settle_check_interval));
  while (true) {
    if (pourer_.region_clear(sim_)) {
      if (pourer_.done()) break;
      pourer_.insert_batch(sim_);
    }
    bool stuck = false;
    advance_to(sim_.step_index() + check, std::string(to_string(Stage::pour)), progress, [&] {
      // A column that reaches the insertion region can never clear it.
      stuck = !pourer_.region_clear(sim_) && mean_kinetic_energy() < scenario_.settle_ke_threshold;
      return stuck;
    });
    if (stuck)
      throw ScenarioError("pour: the column reached the insertion region (pour.z_bottom = " +
                          std::to_string(scenario_.pour_z_bottom) +
                          "); raise pour.z_bottom or pour fewer beads");
    if (sim_.time() > budget)
      throw ScenarioError("pour: beads still in the insertion region after " +
                          std::to_string(budget) + " tau; check time.gravity and pour.z_*");
  }
}

void Protocol::pour_in_settled_batches(const ProgressCallback& progress) {
  // Batch filling (docs/physics.md): pour a batch, let it fall clear and settle, record the floor load
  // against the filling mass, pour the next. A batch may take its fall time plus settle.max_time.
  const double fall = std::sqrt(2.0 * scenario_.pour_z_top / std::max(scenario_.gravity, 1e-12));
  const std::int64_t batch_steps = steps_of(2.0 * fall + scenario_.settle_max_time);
  while (position_.batch_start_step >= 0 || !pourer_.done()) {
    if (position_.batch_start_step < 0) {
      pourer_.insert_batch(sim_);
      position_.batch_start_step = sim_.step_index();
    }
    bool settled = false;
    advance_to(position_.batch_start_step + batch_steps, std::string(to_string(Stage::pour)),
               progress, [&] {
                 return settled = pourer_.region_clear(sim_) &&
                                  mean_kinetic_energy() < scenario_.settle_ke_threshold;
               });
    if (!pourer_.region_clear(sim_))
      throw ScenarioError("pour: a batch did not fall clear of the insertion region within its "
                          "fall time plus settle.max_time; raise pour.z_bottom or settle.max_time");
    sample();
    batch_samples_.push_back(samples_.size() - 1);
    position_.batch_start_step = -1;
  }
}

void Protocol::run(const ProgressCallback& progress) {
  if (position_.stage == 0) {
    if (scenario_.pour_settle_batches) pour_in_settled_batches(progress);
    else pour_continuously(progress);
    end_stage("all " + std::to_string(pourer_.inserted()) + " beads inserted");
  }
  if (position_.stage == 1) {
    bool quiescent = false;
    advance_to(position_.stage_start_step + steps_of(scenario_.settle_max_time),
               std::string(to_string(Stage::settle)), progress,
               [&] { return quiescent = mean_kinetic_energy() < scenario_.settle_ke_threshold; });
    end_stage(quiescent ? "quiescent" : "time limit");
    if (scenario_.motion_wall == "none" || scenario_.motion_duration <= 0) position_.stage = 4;
    else sim_.wall(moving_wall(scenario_)).velocity = Vec3(0, 0, scenario_.motion_velocity);
  }
  if (position_.stage == 2) {
    advance_to(position_.stage_start_step + steps_of(scenario_.motion_duration),
               std::string(to_string(Stage::motion)), progress, {});
    sim_.wall(moving_wall(scenario_)).velocity = Vec3::Zero();
    end_stage("duration");
  }
  if (position_.stage == 3) {
    advance_to(position_.stage_start_step + steps_of(scenario_.relax_time),
               std::string(to_string(Stage::relax)), progress, {});
    end_stage("duration");
  }
  final_frame_step_ = sim_.step_index();
}

std::vector<FrameView> Protocol::frames() const {
  const std::vector<FrameStore::Entry>& stored = frames_->entries();
  std::vector<FrameView> views;
  views.reserve(stored.size() + 1);
  for (std::size_t k = 0; k < stored.size(); ++k) views.push_back({stored[k].step, stored[k].time, stored[k].beads, k});
  // The final state, if the run has ended here and no stored frame holds it already.
  if (final_frame_step_ >= 0 && final_frame_step_ == sim_.step_index() &&
      (stored.empty() || stored.back().step != final_frame_step_))
    views.push_back({sim_.step_index(), sim_.time(), sim_.particles().size(), FrameView::kLive});
  return views;
}

const Particles& Protocol::frame_particles(const FrameView& view, Particles& scratch) const {
  return view.stored == FrameView::kLive ? sim_.particles() : frames_->load(view.stored, scratch);
}

}  // namespace siloscope::dem
