// Checkpoint and resume: a run interrupted and resumed ends bit-identical to one that was not;
// a run can start from another run's final packing.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <fstream>

#include "siloscope/dem/frame_spool.hpp"
#include "siloscope/dem/hdf5_file.hpp"
#include "siloscope/dem/run_file.hpp"

using namespace siloscope::dem;

namespace {

Scenario tiny(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = {"particles.count=150", "silo.radius=2.5",
                                   "pour.volume_fraction=0.2", "settle.max_time=3",
                                   "motion.wall=cylinder", "motion.velocity=0.01",
                                   "motion.duration=1", "motion.relax_time=0.5"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return Scenario::resolve("", "restart test", sets);
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("siloscope_" + name + "_" + std::to_string(::getpid()) + ".h5")).string();
}

// Every frame of `b` is the frame of `a`: step, time and each bead (matched by id).
void expect_same_frames(const Protocol& a, const Protocol& b) {
  const std::vector<FrameView> frames = a.frames(), other = b.frames();
  ASSERT_GT(frames.size(), 10u);
  ASSERT_EQ(frames.size(), other.size());
  Particles scratch_a, scratch_b;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    ASSERT_EQ(frames[k].step, other[k].step) << "frame " << k;
    ASSERT_EQ(frames[k].time, other[k].time) << "frame " << k;
    const Particles& x = a.frame_particles(frames[k], scratch_a);
    const Particles& y = b.frame_particles(other[k], scratch_b);
    ASSERT_EQ(x.size(), y.size()) << "frame " << k;
    std::vector<std::size_t> row_of_id(x.size());
    for (std::size_t i = 0; i < y.size(); ++i) row_of_id.at(static_cast<std::size_t>(y.id[i])) = i;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const std::size_t j = row_of_id.at(static_cast<std::size_t>(x.id[i]));
      ASSERT_EQ(x.position[i], y.position[j]) << "frame " << k << " bead " << x.id[i];
      ASSERT_EQ(x.velocity[i], y.velocity[j]) << "frame " << k << " bead " << x.id[i];
      ASSERT_EQ(x.angular_velocity[i], y.angular_velocity[j]) << "frame " << k << " bead " << x.id[i];
      ASSERT_EQ(x.radius[i], y.radius[j]) << "frame " << k << " bead " << x.id[i];
    }
  }
}

}  // namespace

TEST(Restart, InterruptedAndResumedRunIsBitIdentical) {
  // With frames, so that the trajectory recorded before each interruption has to survive too.
  const Scenario scenario = tiny({"output.frame_interval=0.5"});
  Protocol whole(scenario);
  whole.run();

  const std::string checkpoint = temp_path("checkpoint");
  Protocol first(scenario);
  first.set_checkpoint_writer([&](const Protocol& p) { write_run_file(checkpoint, p, true); }, 0.0);
  // Stop twice in different stages: while pouring, then during the wall motion.
  first.set_stop_time(4.0);
  EXPECT_THROW(first.run(), Interrupted);
  Protocol second = resume_protocol(checkpoint);
  second.set_checkpoint_writer([&](const Protocol& p) { write_run_file(checkpoint, p, true); }, 0.0);
  second.set_stop_time(whole.stages().at(1).end_time + 0.5);
  EXPECT_THROW(second.run(), Interrupted);
  Protocol third = resume_protocol(checkpoint);
  third.run();
  std::filesystem::remove(checkpoint);

  const Particles& a = whole.simulation().particles();
  const Particles& b = third.simulation().particles();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.position[i], b.position[i]) << i;
    ASSERT_EQ(a.velocity[i], b.velocity[i]) << i;
    ASSERT_EQ(a.angular_velocity[i], b.angular_velocity[i]) << i;
  }
  ASSERT_EQ(whole.samples().size(), third.samples().size());
  EXPECT_EQ(whole.samples().back().apparent_mass, third.samples().back().apparent_mass);
  EXPECT_EQ(whole.simulation().step_index(), third.simulation().step_index());

  expect_same_frames(whole, third);
}

TEST(Restart, ResumedRunWithSpooledFramesIsBitIdentical) {
  // As dem does it: frames spooled to disk, the checkpoint counting them; the first run goes on
  // past its checkpoint and is then "killed" in the middle of a frame, so the spool holds frames
  // the resume must drop, and a half-written one.
  const Scenario scenario = tiny({"output.frame_interval=0.5"});
  Protocol whole(scenario);
  whole.run();

  const std::string checkpoint = temp_path("spooled_checkpoint"), spool = temp_path("spool") + ".frames";
  std::optional<SpooledFrames> counted;
  {
    Protocol first(scenario);
    first.set_frame_store(FrameSpool::create(spool));
    first.set_checkpoint_writer([&](const Protocol& p) { write_run_file(checkpoint, p, true); }, 3.0);
    first.set_stop_time(whole.stages().at(1).end_time + 0.5);
    EXPECT_THROW(first.run(), Interrupted);  // checkpoints at t = 3, 6, ... and at the stop
    counted = spooled_frames(checkpoint);
    ASSERT_TRUE(counted.has_value());
    ASSERT_GT(counted->count, 5u);
    ASSERT_EQ(counted->count, first.frame_store().entries().size());
    EXPECT_EQ(counted->token, first.frame_store().token());
  }
  {
    // Two more whole frames after the checkpoint, then one cut off by the kill.
    const auto extra = FrameSpool::reopen(spool, counted->count, counted->token);
    extra->append(999999, 99.9, whole.simulation().particles());
    extra->append(999998, 99.8, whole.simulation().particles());
    std::ofstream(spool + "/" + std::to_string(counted->count + 2) + ".h5.part") << "half a frame";
  }
  EXPECT_THROW(FrameSpool::reopen(spool, counted->count, counted->token + 1), h5::Error);  // another run's
  Protocol second = resume_protocol(checkpoint);
  EXPECT_TRUE(second.frames().empty());  // the checkpoint holds none itself
  second.set_frame_store(FrameSpool::reopen(spool, counted->count, counted->token));
  EXPECT_EQ(second.frame_store().entries().size(), counted->count);
  second.run();
  expect_same_frames(whole, second);

  // The run file copies them in from the spool: the same trajectory as from memory.
  const std::string from_memory = temp_path("traj_memory"), from_spool = temp_path("traj_spool");
  write_run_file(from_memory, whole, true);
  write_run_file(from_spool, second, true);
  for (const char* name : {"position", "velocity", "angular_velocity"}) {
    const std::string dataset = std::string("/particles/grains/") + name + "/value";
    const std::vector<double> a = h5::File::open_read(from_memory).read_doubles(dataset),
                              b = h5::File::open_read(from_spool).read_doubles(dataset);
    ASSERT_EQ(a.size(), b.size()) << name;
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << name << " element " << i;
  }
  const std::vector<std::int64_t> a = h5::File::open_read(from_memory).read_ints("/particles/grains/id/value"),
                                  b = h5::File::open_read(from_spool).read_ints("/particles/grains/id/value");
  EXPECT_EQ(a, b);
  EXPECT_GT(std::count(a.begin(), a.end(), kAbsentId), 0);  // the early frames have rows for beads not yet poured
  for (const std::string& path : {checkpoint, from_memory, from_spool}) std::filesystem::remove(path);
  std::filesystem::remove_all(spool);
}

TEST(FrameSpool, FramesComeBackAndAReopenKeepsTheCountedOnes) {
  const std::string directory = temp_path("spool_unit") + ".frames";
  Particles p;
  for (int i = 0; i < 3; ++i) p.add(Vec3(i, 0.5 * i, 1.0 / 3 + i), Vec3(0, 0, -i), 0.5 + 0.01 * i, 1.0 + i, 7 - i);
  std::uint64_t token = 0;
  {
    auto spool = FrameSpool::create(directory);
    token = spool->token();
    spool->append(10, 1.0, p);
    p.add(Vec3(9, 9, 9), Vec3(1, 2, 3), 0.5, 1.0, 42);
    p.angular_velocity.back() = Vec3(-1, 0.25, 3);
    spool->append(20, 2.0, p);
    spool->append(30, 3.0, p);
    Particles scratch;
    const Particles& back = spool->load(1, scratch);
    EXPECT_EQ(back.position, p.position);
    EXPECT_EQ(back.velocity, p.velocity);
    EXPECT_EQ(back.angular_velocity, p.angular_velocity);
    EXPECT_EQ(back.radius, p.radius);
    EXPECT_EQ(back.mass, p.mass);
    EXPECT_EQ(back.id, p.id);
    EXPECT_EQ(spool->load(0, scratch).size(), 3u);
  }
  EXPECT_NE(FrameSpool::create(directory + "2")->token(), token);  // spools are told apart
  std::filesystem::remove_all(directory + "2");
  auto reopened = FrameSpool::reopen(directory, 2, token);
  ASSERT_EQ(reopened->entries().size(), 2u);
  EXPECT_EQ(reopened->entries()[1].step, 20);
  EXPECT_EQ(reopened->entries()[1].time, 2.0);
  EXPECT_EQ(reopened->entries()[1].beads, 4u);
  EXPECT_FALSE(std::filesystem::exists(directory + "/2.h5"));  // the uncounted frame is gone
  reopened->append(40, 4.0, p);
  ASSERT_EQ(reopened->entries().size(), 3u);
  Particles scratch;
  EXPECT_EQ(reopened->load(2, scratch).id, p.id);
  EXPECT_EQ(reopened->entries()[2].step, 40);
  reopened.reset();
  EXPECT_THROW(FrameSpool::reopen(directory, 5, token), h5::Error);  // the checkpoint counts more
  std::filesystem::remove_all(directory);
}

TEST(RunFile, TrajectoryEndsWithTheFinalState) {
  // Frames every 1.5 tau, so the run's end (t = 1 + 0.5 after settling) is not one of them and
  // the last frame is the final state itself (written in place, not from a copy).
  Protocol run(tiny({"output.frame_interval=1.5"}));
  run.run();
  const std::string path = temp_path("trajectory");
  write_run_file(path, run, true);
  const h5::File f = h5::File::open_read(path);
  std::vector<hsize_t> shape;
  const std::vector<double> position = f.read_doubles("/particles/grains/position/value", &shape);
  const std::vector<double> velocity = f.read_doubles("/particles/grains/velocity/value");
  const std::vector<std::int64_t> step = f.read_ints("/particles/grains/position/step");
  std::filesystem::remove(path);
  const Simulation& sim = run.simulation();
  const Particles& p = sim.particles();
  ASSERT_EQ(shape.size(), 3u);
  ASSERT_GE(shape[0], 2u);  // stored frames, then the final one
  ASSERT_EQ(shape[1], p.size());
  ASSERT_EQ(step.size(), shape[0]);
  EXPECT_EQ(step.back(), sim.step_index());
  EXPECT_LT(step[step.size() - 2], step.back());
  const std::size_t last = (shape[0] - 1) * shape[1] * 3;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t row = last + 3 * static_cast<std::size_t>(p.id[i]);
    for (int c = 0; c < 3; ++c) {
      ASSERT_EQ(position[row + c], p.position[i][c]) << "bead " << p.id[i];
      ASSERT_EQ(velocity[row + c], p.velocity[i][c]) << "bead " << p.id[i];
    }
  }
}

TEST(Restart, RunStartsFromAnotherRunsPacking) {
  const std::string packing = temp_path("packing");
  Protocol pour(tiny({"motion.wall=none"}));
  pour.run();
  write_run_file(packing, pour, true);

  Protocol next(tiny({"initial.packing=" + packing, "walls.mu_cylinder=0.9"}));
  EXPECT_EQ(next.stages().at(0).name, "pour");
  EXPECT_NE(next.stages().at(0).ended_by.find("from packing"), std::string::npos);
  const Particles& start = next.simulation().particles();
  const Particles& poured = pour.simulation().particles();
  ASSERT_EQ(start.size(), poured.size());
  for (std::size_t i = 0; i < start.size(); ++i) ASSERT_EQ(start.position[i], poured.position[i]);
  next.run();
  EXPECT_EQ(next.stages().back().name, "relax");
  EXPECT_DOUBLE_EQ(next.simulation().wall(WallKind::kCylinder).mu, 0.9);

  // Interrupted during its motion and resumed: the same end, and its run file records the same
  // scenario, packing included (a case cache checks a run file's scenario against its case's).
  const Scenario from_packing = tiny({"initial.packing=" + packing, "walls.mu_cylinder=0.9"});
  const std::string checkpoint = temp_path("packing_checkpoint");
  Protocol first(from_packing);
  first.set_checkpoint_writer([&](const Protocol& p) { write_run_file(checkpoint, p, true); }, 0.0);
  first.set_stop_time(next.stages().at(1).end_time + 0.5);
  EXPECT_THROW(first.run(), Interrupted);
  Protocol resumed = resume_protocol(checkpoint);
  EXPECT_EQ(resumed.scenario().initial_packing, packing);
  EXPECT_EQ(resumed.stages().at(0).ended_by, next.stages().at(0).ended_by);
  resumed.run();
  const std::string whole_file = temp_path("packing_whole"), resumed_file = temp_path("packing_resumed");
  write_run_file(whole_file, next, true);
  write_run_file(resumed_file, resumed, true);
  EXPECT_EQ(read_run_file(resumed_file).scenario_toml, read_run_file(whole_file).scenario_toml);
  const Particles& a = next.simulation().particles();
  const Particles& b = resumed.simulation().particles();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.position[i], b.position[i]) << i;
  for (const std::string& f : {checkpoint, whole_file, resumed_file, packing}) std::filesystem::remove(f);
}

TEST(Restart, OutputIsNeverOverwrittenWithoutForce) {
  const std::string path = temp_path("exists");
  { std::ofstream(path) << "x"; }
  EXPECT_THROW(check_output_path(path, false), ScenarioError);
  EXPECT_NO_THROW(check_output_path(path, true));
  std::filesystem::remove(path);
}

TEST(Restart, CorruptOrMissingRunFileIsAClearError) {
  const std::string path = temp_path("corrupt");
  { std::ofstream(path) << "not hdf5"; }
  try {
    read_run_file(path);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THROW(read_final_state(path), std::exception);
}

TEST(RunFile, SlabsCrossChunksAndFramesWithoutLosingARow) {
  // More rows than a chunk holds, not a multiple of it, in two frames; and a 1-wide dataset.
  const hsize_t n = 3 * (h5::File::kChunkElements / 3) + 1234;
  const std::string path = temp_path("slabs");
  {
    h5::File f = h5::File::create(path);
    f.create("/frames", {2, n, 3}, false);
    for (hsize_t frame = 0; frame < 2; ++frame) {
      h5::SlabWriter<double> rows(f, "/frames", n, 3, frame);
      for (hsize_t i = 0; i < n; ++i) rows.push({double(frame), double(i), -double(i)});
      rows.finish();
    }
    h5::SlabWriter<std::int64_t> ids(f, "/ids", n, 1);
    for (hsize_t i = 0; i < n; ++i) ids.push({std::int64_t(7 * i)});
    ids.finish();
    h5::SlabWriter<double> short_rows(f, "/short", 4, 3);
    short_rows.push({1, 2, 3});
    EXPECT_THROW(short_rows.finish(), h5::Error);  // 1 row of 4: an error, not a short dataset
    EXPECT_THROW(short_rows.push({1, 2}), h5::Error);
  }
  h5::File f = h5::File::open_read(path);
  std::vector<hsize_t> shape;
  const std::vector<double> frames = f.read_doubles("/frames", &shape);
  ASSERT_EQ(shape, (std::vector<hsize_t>{2, n, 3}));
  for (hsize_t frame = 0; frame < 2; ++frame)
    for (hsize_t i = 0; i < n; ++i) {
      const double* row = &frames[(frame * n + i) * 3];
      ASSERT_EQ(row[0], double(frame));
      ASSERT_EQ(row[1], double(i));
      ASSERT_EQ(row[2], -double(i));
    }
  const std::vector<std::int64_t> ids = f.read_ints("/ids");
  ASSERT_EQ(ids.size(), n);
  for (hsize_t i = 0; i < n; ++i) ASSERT_EQ(ids[i], std::int64_t(7 * i));
  std::filesystem::remove(path);
}
