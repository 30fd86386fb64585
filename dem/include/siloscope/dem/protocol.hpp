// The paper's protocol as stages: pour, settle to quiescence, drag a wall, stop and relax;
// observables sampled on a fixed step grid and at the end of every stage. Resumable: the whole
// protocol position is part of its state, so a checkpointed run continues bit for bit.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "siloscope/dem/measure.hpp"
#include "siloscope/dem/pour.hpp"
#include "siloscope/dem/scenario.hpp"
#include "siloscope/dem/stage.hpp"

namespace siloscope::dem {

struct StageRecord {
  std::string name;
  std::int64_t end_step = 0;
  double end_time = 0.0;
  std::string ended_by;  // e.g. "quiescent", "time limit", "duration"
};

struct Sample {
  std::int64_t step = 0;
  double time = 0.0;
  int stage = 0;
  std::int64_t particles = 0;
  double kinetic_energy_per_bead = 0.0;  // m g d
  double apparent_mass = 0.0;            // floor force / g, in m
  double filling_mass = 0.0;             // N m
  double cylinder_force_z = 0.0;         // force of the grains on the cylinder along z
  double pair_coulomb_share = 0.0, wall_coulomb_share = 0.0, coordination = 0.0;
  double wall_velocity = 0.0;
  double floor_coulomb_share = 0.0;
  SlabProfiles profile;
  std::vector<double> sigma_zz_cg, volume_fraction_cg;  // coarse-grained, at the slab centres
  double momentum_residual = 0.0;   // RMS of the balance residual over rho g
  double floor_stress_force = 0.0, floor_stress_profile = 0.0;
  std::vector<double> pair_histogram, wall_histogram;  // of |F_t|/(mu |F_n|), 20 bins on [0, 1]
};

struct Frame {
  std::int64_t step = 0;
  double time = 0.0;
  Particles particles;  // without force and torque, which no output needs

  // A copy of what the trajectory writes (positions, velocities, spins, radii, masses, ids).
  static Frame of(std::int64_t step, double time, const Particles& p) {
    Frame f{step, time, {}};
    f.particles.position = p.position;
    f.particles.velocity = p.velocity;
    f.particles.angular_velocity = p.angular_velocity;
    f.particles.radius = p.radius;
    f.particles.mass = p.mass;
    f.particles.id = p.id;
    return f;
  }
};

// A frame to write: one of the store's (Protocol::frame_particles loads it) or the final state,
// read in place from the simulation.
struct FrameView {
  static constexpr std::size_t kLive = static_cast<std::size_t>(-1);
  std::int64_t step;
  double time;
  std::size_t beads;
  std::size_t stored;  // index into the frame store; kLive for the final state
};

// Where a run's recorded trajectory frames go. In memory unless the protocol is given another
// store: `dem` spools them to disk beside the run (FrameSpool), so that a long trajectory of a
// large column costs disk space, not memory.
class FrameStore {
 public:
  struct Entry {
    std::int64_t step;
    double time;
    std::size_t beads;
  };
  virtual ~FrameStore() = default;
  virtual void append(std::int64_t step, double time, const Particles& particles) = 0;
  virtual const std::vector<Entry>& entries() const = 0;
  // Frame k's beads (positions, velocities, spins, radii, masses, ids), loaded into `scratch`
  // unless the store holds them in memory.
  virtual const Particles& load(std::size_t k, Particles& scratch) const = 0;
  // True if the frames outlive the process: a checkpoint then records how many there are and
  // the store's token, not the frames themselves.
  virtual bool persistent() const { return false; }
  virtual std::uint64_t token() const { return 0; }
};

class MemoryFrameStore final : public FrameStore {
 public:
  void append(std::int64_t step, double time, const Particles& particles) override {
    frames_.push_back(Frame::of(step, time, particles));
    entries_.push_back({step, time, particles.size()});
  }
  const std::vector<Entry>& entries() const override { return entries_; }
  const Particles& load(std::size_t k, Particles&) const override { return frames_.at(k).particles; }

 private:
  std::vector<Frame> frames_;
  std::vector<Entry> entries_;
};

// Reports progress: stage name, fraction done (negative when unknown), a status text.
using ProgressCallback = std::function<void(const std::string& stage, double fraction,
                                            const Simulation& sim, const std::string& status)>;

// Thrown when a stop was requested (signal or stop time); the checkpoint has been written.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The protocol's own position, saved with every checkpoint.
struct ProtocolPosition {
  int stage = 0;  // the running Stage as its index in kStages; 4 when finished
  std::int64_t stage_start_step = 0;
  std::int64_t inserted = 0;
  std::string rng_state;
  // Batch filling: a batch is in and not yet settled since this step (-1: none pending).
  std::int64_t batch_start_step = -1;
};

// How a protocol begins: afresh (from initial.packing when it is set), or to be restored from a
// checkpoint (resume_protocol), which reads no packing but keeps the scenario as it was, so that
// the resumed run's file records the same scenario as an uninterrupted one.
enum class ProtocolStart { kFresh, kResumed };

class Protocol {
 public:
  // A fresh run; with initial.packing set it starts from that run file's final state.
  explicit Protocol(const Scenario& scenario, ProtocolStart start = ProtocolStart::kFresh);

  void run(const ProgressCallback& progress = {});

  // Called at every checkpoint interval and when a stop is requested.
  void set_checkpoint_writer(std::function<void(const Protocol&)> writer, double interval) {
    checkpoint_writer_ = std::move(writer);
    checkpoint_interval_ = interval;
  }
  // Stop (with a checkpoint) once simulated time reaches `time`; and on an external flag.
  void set_stop_time(double time) { stop_time_ = time; }
  void set_stop_flag(const std::atomic<bool>* flag) { stop_flag_ = flag; }

  const Scenario& scenario() const { return scenario_; }
  const Simulation& simulation() const { return sim_; }
  Simulation& simulation() { return sim_; }
  const std::vector<StageRecord>& stages() const { return stages_; }
  const std::vector<Sample>& samples() const { return samples_; }
  // The trajectory as the writers see it: the stored frames, then, once a run has ended, the
  // final state read in place from the simulation (no copy: the end of a run is its memory peak).
  std::vector<FrameView> frames() const;
  const Particles& frame_particles(const FrameView& view, Particles& scratch) const;
  // Frames go to `store` from now on (before the first is recorded, or on resume with a store
  // that holds the frames recorded so far).
  void set_frame_store(std::unique_ptr<FrameStore> store) { frames_ = std::move(store); }
  const FrameStore& frame_store() const { return *frames_; }
  const SlabGrid& slabs() const { return slabs_; }
  // Batch filling: the sample index recorded after each batch settled.
  const std::vector<std::size_t>& batch_samples() const { return batch_samples_; }
  bool finished() const { return position_.stage >= 4; }
  // Wall time spent so far on sampling observables, storing frames and writing checkpoints (in
  // this process), in seconds: the part of a run that is measurement, not stepping.
  double output_seconds() const { return output_seconds_; }
  ProtocolPosition position() const;

  // Restores a checkpointed protocol (used by the run-file reader).
  void restore(const SimulationState& state, const ProtocolPosition& position,
               std::vector<StageRecord> stages, std::vector<Sample> samples,
               std::vector<Frame> frames, std::vector<std::size_t> batch_samples = {});

 private:
  // Steps until `end_step` or until stop_early() says so at a check; true if stopped early.
  bool advance_to(std::int64_t end_step, const std::string& stage, const ProgressCallback& progress,
                  const std::function<bool()>& stop_early);
  void sample();
  void pour_continuously(const ProgressCallback& progress);
  void pour_in_settled_batches(const ProgressCallback& progress);
  void end_stage(const std::string& why);
  double mean_kinetic_energy() const;
  std::int64_t steps_of(double duration) const;

  Scenario scenario_;
  Simulation sim_;
  Pourer pourer_;
  SlabGrid slabs_;
  ProtocolPosition position_;
  std::vector<StageRecord> stages_;
  std::vector<Sample> samples_;
  std::unique_ptr<FrameStore> frames_ = std::make_unique<MemoryFrameStore>();
  std::int64_t final_frame_step_ = -1;  // the step run() ended at: frames() adds it, live
  std::vector<std::size_t> batch_samples_;
  std::function<void(const Protocol&)> checkpoint_writer_;
  double checkpoint_interval_ = 0.0;
  double output_seconds_ = 0.0;
  double stop_time_ = -1.0;
  const std::atomic<bool>* stop_flag_ = nullptr;
};

}  // namespace siloscope::dem
