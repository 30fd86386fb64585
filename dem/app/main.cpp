// dem: command-line front end of the DEM engine (run a scenario, list keys, show a scenario).
#include <omp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "siloscope/dem/analysis.hpp"
#include "siloscope/dem/progress.hpp"
#include "siloscope/dem/frame_spool.hpp"
#include "siloscope/dem/packing_import.hpp"
#include "siloscope/dem/protocol.hpp"
#include "siloscope/dem/version.hpp"
#include "siloscope/dem/run_file.hpp"
#include "siloscope/dem/scenario.hpp"

using namespace siloscope::dem;

namespace {

std::atomic<bool> stop_requested{false};
extern "C" void request_stop(int) { stop_requested = true; }

// Runs (or continues) a protocol writing `out`; checkpoints go to out + ".checkpoint" until the
// run is complete, then the finished file is renamed into place and the checkpoint removed.
int execute(Protocol& protocol, const std::string& label, const std::string& out, bool force,
            double stop_at) {
  const Scenario& sc = protocol.scenario();
  const int team = sc.threads > 0 ? sc.threads : omp_get_max_threads();
  std::printf("dem: %s, N = %lld, R = %g d, mu = %g, mu_w = %g, seed %llu, %d thread(s)\n",
              label.c_str(), static_cast<long long>(sc.particle_count), sc.silo_radius,
              sc.contact.mu, sc.mu_cylinder, static_cast<unsigned long long>(sc.seed), team);
  std::printf("dem: dt = %g tau, linear-spring contact time %.3g tau (%.0f steps per contact)\n",
              sc.dt, sc.contact_time(), sc.contact_time() / sc.dt);
  std::printf("dem: contact kernel %s (SILOSCOPE_KERNEL; every choice gives the same result)\n",
              std::string(kernel_isa_name(protocol.simulation().kernel_isa())).c_str());
  const std::string spool = frame_spool_path_for(out);
  if (sc.frame_interval > 0) {
    // Spooled frames go to disk as they are recorded (positions, velocities, spins, radius,
    // mass, id: 96 bytes a bead); the run file copies them in at the end.
    std::printf("dem: a trajectory frame every %g tau (%.3g MB each), %s until the run ends\n",
                sc.frame_interval, 96.0 * static_cast<double>(sc.particle_count) / 1e6,
                protocol.frame_store().persistent() ? ("spooled to " + spool + "/").c_str() : "held in memory");
  }
  std::fflush(stdout);

  const std::string checkpoint = checkpoint_path_for(out);
  protocol.set_checkpoint_writer(
      [&](const Protocol& p) { write_run_file(checkpoint, p, true); }, sc.checkpoint_interval);
  protocol.set_stop_flag(&stop_requested);
  if (stop_at >= 0) protocol.set_stop_time(stop_at);
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);

  ProgressLine line;
  const auto start = std::chrono::steady_clock::now();
  const std::int64_t first_step = protocol.simulation().step_index();
  auto last_wall = start;
  std::int64_t last_steps = first_step;
  double rate = 0.0;
  try {
    protocol.run([&](const std::string& stage, double fraction, const Simulation& sim,
                     const std::string& status) {
      const auto now = std::chrono::steady_clock::now();
      const double seconds = std::chrono::duration<double>(now - last_wall).count();
      if (seconds > 0.2) {
        rate = (sim.step_index() - last_steps) / seconds;
        last_wall = now;
        last_steps = sim.step_index();
      }
      line.update(stage, fraction, rate, "steps/s",
                  "t=" + std::to_string(sim.time()).substr(0, 7) + " " + status);
    });
  } catch (const Interrupted& e) {
    line.finish();
    std::printf("dem: %s; checkpoint %s; continue with: dem resume %s\n", e.what(),
                checkpoint.c_str(), out.c_str());
    return 3;
  }
  line.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The run is over and measured: its pair results make room for the writer's buffers.
  protocol.simulation().release_pair_results();
  write_outputs(out, protocol, force);
  std::filesystem::remove(checkpoint);
  std::filesystem::remove_all(spool);

  const Simulation& sim = protocol.simulation();
  for (const StageRecord& s : protocol.stages())
    std::printf("dem: stage %-7s ended at t = %8.2f tau (step %lld): %s\n", s.name.c_str(),
                s.end_time, static_cast<long long>(s.end_step), s.ended_by.c_str());
  const Sample& last = protocol.samples().back();
  const double steps = double(sim.step_index() - first_step);
  std::printf("dem: %.0f steps in %.1f s wall, %.3g particle-steps/s\n", steps, wall,
              steps * sim.particles().size() / wall);
  // Without sampling, frames, checkpoints and the set-up before the first step (the first
  // neighbour list and forces): the rate to set beside another code's loop time, which leaves out
  // the same set-up (LAMMPS's "Loop time").
  const double output = protocol.output_seconds(), setup = sim.setup_seconds();
  const double stepping = wall - output - setup;
  std::printf("dem: stepping %.1f s (%.1f s measuring and writing, %.1f s setting up the first "
              "neighbour list and forces), %.3g particle-steps/s\n",
              stepping, output, setup, steps * sim.particles().size() / std::max(stepping, 1e-9));
  std::printf("dem: final mean kinetic energy per bead %.3g m g d\n", last.kinetic_energy_per_bead);
  std::printf("dem: apparent mass %.1f m of filling mass %.1f m: M_app/M_fill = %.4f\n",
              last.apparent_mass, last.filling_mass, last.apparent_mass / last.filling_mass);
  std::printf("dem: wrote %s (+ %s for ParaView, %s for OVITO)\n", out.c_str(),
              sidecar_path(out, ".xdmf").c_str(), sidecar_path(out, ".dump").c_str());
  return 0;
}

int run(const std::string& path, const std::vector<std::string>& sets, const std::string& out,
        bool force, int threads, double stop_at) {
  Scenario sc = Scenario::load(path, sets);
  if (threads > 0) sc.threads = threads;
  if (sc.threads > 0) omp_set_num_threads(sc.threads);
  for (const std::string& path : output_paths(out)) check_output_path(path, force);
  // What an interrupted run to the same output left is not scratch while it can be resumed, that
  // is while its checkpoint is there; frames without a checkpoint (a run killed before its
  // first) can never be resumed and are cleared.
  const std::string checkpoint = checkpoint_path_for(out), spool = frame_spool_path_for(out);
  if (std::filesystem::exists(checkpoint) && !force)
    throw ScenarioError("an interrupted run to " + out + " left " + checkpoint +
                        (std::filesystem::exists(spool) ? " and " + spool + "/" : std::string()) +
                        ": `dem resume " + out + "` continues it, --force starts afresh and removes them");
  std::filesystem::remove(checkpoint);
  std::filesystem::remove_all(spool);
  Protocol protocol(sc);
  if (sc.frame_interval > 0) protocol.set_frame_store(FrameSpool::create(spool));
  return execute(protocol, path.empty() ? "embedded default" : path, out, force, stop_at);
}

int resume(const std::string& out, int threads, double stop_at) {
  const std::string checkpoint = checkpoint_path_for(out);
  if (!std::filesystem::exists(checkpoint)) {
    if (std::filesystem::exists(out)) {
      try {
        if (!run_is_complete(out)) throw ScenarioError("it records an unfinished run");
      } catch (const std::exception& e) {
        throw ScenarioError("cannot resume " + out + ": there is no checkpoint " + checkpoint +
                            ", and " + out + " is not a complete run file (" + e.what() + ")");
      }
      std::printf("dem: %s is complete; nothing to resume\n", out.c_str());
      return 0;
    }
    throw ScenarioError("no checkpoint " + checkpoint + " to resume " + out + " from");
  }
  for (const std::string& path : output_paths(out)) check_output_path(path, true);
  Protocol protocol = resume_protocol(checkpoint);
  if (const auto spooled = spooled_frames(checkpoint))
    protocol.set_frame_store(FrameSpool::reopen(frame_spool_path_for(out), spooled->count, spooled->token));
  const int team = threads > 0 ? threads : protocol.scenario().threads;
  if (team > 0) omp_set_num_threads(team);
  return execute(protocol, "resumed " + checkpoint, out, true, stop_at);
}

int import(const std::string& path, const std::string& format_name, double silo_radius,
           const UnitConversion& units, const std::string& out, bool force) {
  const PackingFormat format = parse_packing_format(format_name);
  const ForeignPacking packing = read_foreign_packing(path, format);
  const ImportReport r = import_packing(packing, units, silo_radius, path, out, force);
  std::printf("dem: imported %zu beads from %s (%s%s), d = %.6g to %.6g, top of the column %.6g d\n",
              r.beads, path.c_str(), to_string(format),
              format == PackingFormat::LammpsData ? "" : (", step " + std::to_string(packing.timestep)).c_str(),
              r.diameter_min, r.diameter_max, r.top);
  if (!r.has_velocity) std::printf("dem: the file has no velocities: set to zero\n");
  if (!r.has_angular_velocity) std::printf("dem: the file has no angular velocities: set to zero\n");
  std::printf("dem: no contact history is carried over: every tangential spring starts released\n");
  std::printf("dem: wrote %s; use it with --set initial.packing=%s --set silo.radius=%g\n", out.c_str(),
              out.c_str(), silo_radius);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  // Arrays of 128 KB and more get their own mappings and go back to the system when freed.
  // glibc would otherwise raise this threshold after the first such free, and the arrays of
  // set-up (the packing read, the first sort) would stay resident for the whole run as holes in
  // the heap: 2.2 MB, 110 bytes per particle, at N = 20000.
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
#endif
  // A write past the file-size limit (ulimit -f) fails with EFBIG, like one on a full disk, and
  // is reported and cleaned up like it, instead of killing the process mid-file.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"Siloscope DEM: spheres poured into a cylindrical silo, Hertzian history contacts"};
  app.require_subcommand(1);
  // compare checks that the dem it runs is the engine it resolved the scenarios with.
  app.set_version_flag("--version", version_line());
  std::string scenario, out = "run.h5";
  std::vector<std::string> sets;
  bool force = false;
  int threads = 0;

  CLI::App* run_cmd = app.add_subcommand("run", "pour, settle and (optionally) drag a wall");
  run_cmd->add_option("scenario", scenario, "scenario TOML file (default: the embedded small silo)")
      ->check(CLI::ExistingFile);
  run_cmd->add_option("--out,-o", out, "output run file (HDF5, H5MD layout)");
  run_cmd->add_flag("--force", force,
                    "overwrite the output file if it exists, and discard an interrupted run's checkpoint and frames");
  run_cmd->add_option("--set", sets, "override a scenario key: --set silo.radius=6 (repeatable)");
  run_cmd->add_option("--threads", threads, "OpenMP threads (default: the scenario's, else all)")
      ->check(CLI::Range(0, 4096));

  double stop_at = -1.0;
  run_cmd->add_option("--stop-at", stop_at, "stop with a checkpoint once simulated time reaches this (tau)");
  CLI::App* resume_cmd = app.add_subcommand("resume", "continue an interrupted run from its checkpoint");
  std::string resume_out;
  resume_cmd->add_option("run", resume_out, "the run file the interrupted run was writing")->required();
  resume_cmd->add_option("--threads", threads, "OpenMP threads (default: the scenario's)")
      ->check(CLI::Range(0, 4096));
  resume_cmd->add_option("--stop-at", stop_at, "stop again once simulated time reaches this (tau)");

  CLI::App* analyze_cmd = app.add_subcommand(
      "analyze", "summarise a run file: stages, M_app, Coulomb shares, checks; or the seeds of a case");
  std::vector<std::string> analyze_paths;
  analyze_cmd
      ->add_option("run", analyze_paths,
                   "run file; several: the seeds of one case, M_app(M_fill) as mean +- standard error")
      ->required()
      ->check(CLI::ExistingFile);

  CLI::App* import_cmd =
      app.add_subcommand("import", "bring a LAMMPS or LIGGGHTS packing in as a packing file for initial.packing");
  std::string import_path, import_format, import_out;
  double import_radius = 0.0;
  UnitConversion import_units;
  import_cmd->add_option("file", import_path, "LAMMPS data file or LAMMPS/LIGGGHTS text dump")->required();
  import_cmd->add_option("--format", import_format, "lammps-data, lammps-dump or liggghts-dump")->required();
  import_cmd->add_option("--silo-radius", import_radius, "silo radius R in bead diameters d (the length unit)")
      ->required();
  import_cmd->add_option("--out,-o", import_out, "packing file to write (HDF5)")->required();
  import_cmd->add_option("--length-unit", import_units.length,
                         "the file's length of one d (default 1: the file is in units of d)");
  import_cmd->add_option("--gravity", import_units.gravity,
                         "g in the file's units (default 1), for velocities and spins");
  import_cmd->add_flag("--force", force, "overwrite the output file if it exists");

  CLI::App* keys_cmd = app.add_subcommand("keys", "list every scenario key with its unit");
  CLI::App* show_cmd = app.add_subcommand("show", "print the resolved scenario as TOML");
  show_cmd->add_option("scenario", scenario, "scenario TOML file")->check(CLI::ExistingFile);
  show_cmd->add_option("--set", sets, "override a scenario key (repeatable)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::string message = e.what();
    std::replace(message.begin(), message.end(), '\n', ' ');
    std::fprintf(stderr, "dem: error: %s (dem --help lists the options)\n", message.c_str());
    return 1;
  }
  try {
    if (*run_cmd) return run(scenario, sets, out, force, threads, stop_at);
    if (*resume_cmd) return resume(resume_out, threads, stop_at);
    if (*analyze_cmd) {
      std::vector<RunData> runs;
      for (const std::string& path : analyze_paths) runs.push_back(read_run_file(path));
      std::cout << (runs.size() == 1 ? summarize(runs.front()) : summarize_seeds(runs, analyze_paths));
      return 0;
    }
    if (*import_cmd) return import(import_path, import_format, import_radius, import_units, import_out, force);
    if (*keys_cmd) {
      std::cout << scenario_keys_help();
      return 0;
    }
    if (*show_cmd) {
      std::cout << Scenario::load(scenario, sets).resolved_text();
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
