// The run file: an HDF5 file laid out after H5MD 1.1, written whole to a temporary name and
// renamed, so a reader never sees half a file. This header is the engine's side (the writer,
// run_file_writer.cpp; the checkpoint and the resume, checkpoint.cpp; the trajectory frames,
// trajectory.cpp; the sidecars, sidecars.cpp); the reader the comparison layer uses, which needs
// no engine, is run_file_reader.hpp, and the paths of the files beside a run run_file_paths.hpp.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "siloscope/dem/protocol.hpp"
#include "siloscope/dem/run_file_paths.hpp"
#include "siloscope/dem/run_file_reader.hpp"
#include "siloscope/dem/simulation.hpp"

namespace siloscope::dem {

namespace h5 {
class File;
}

// Sidecars next to the run file RUN.h5: RUN.xdmf (ParaView: the beads of every frame with
// radius and velocity, reading the HDF5 datasets) and RUN.dump (a LAMMPS-style text dump that
// OVITO reads). Same overwrite rule and temporary-name-then-rename as the run file.
void write_sidecars(const std::string& run_path, const Protocol& protocol, bool overwrite);

// Throws unless `path` can be written: not empty, not a directory, in a writable directory that
// exists, and not an existing file unless `overwrite`. Called before any work is done.
void check_output_path(const std::string& path, bool overwrite);

void write_run_file(const std::string& path, const Protocol& protocol, bool overwrite);
// The run file and its sidecars, each written whole under a temporary name; renamed into place
// only once all are written, so that a failure (a full disk) leaves the earlier files as they
// were and no part file behind.
void write_outputs(const std::string& run_path, const Protocol& protocol, bool overwrite);

// The simulation state saved in a run file's /checkpoint group (its final state, or where an
// interrupted run stopped).
SimulationState read_final_state(const std::string& path);
// Rebuilds a protocol from a checkpoint (scenario, state, protocol position, samples so far, and
// the trajectory frames unless they were spooled: see spooled_frames).
Protocol resume_protocol(const std::string& checkpoint_path);
// How many frames the spool held when the checkpoint was written, and the spool's token; none if
// the checkpoint holds its frames itself.
struct SpooledFrames {
  std::size_t count;
  std::uint64_t token;
};
std::optional<SpooledFrames> spooled_frames(const std::string& checkpoint_path);

// Arrays of 3-vectors as run files and frame spools store them, [N, 3] doubles: written in place
// (compressed unless told not), and read back (throws, naming `what`, unless a multiple of 3).
void write_vectors(h5::File& f, const std::string& name, const std::vector<Vec3>& v, bool compress = true);
std::vector<Vec3> unflatten(const std::vector<double>& v, const std::string& what);

}  // namespace siloscope::dem
