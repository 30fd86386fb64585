// The sidecars of a run file: RUN.xdmf for ParaView and RUN.dump for OVITO (see run_file.hpp).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "run_file_parts.hpp"
#include "siloscope/dem/run_file.hpp"

namespace siloscope::dem {
namespace fs = std::filesystem;

namespace {
void write_text(const std::string& temporary, const std::string& path,
                const std::function<void(std::ostream&)>& body) {
  std::ofstream out(temporary);
  if (!out) throw ScenarioError("cannot write " + temporary);
  body(out);
  out.close();  // the last buffer goes out here: a full disk shows only now
  if (!out) throw ScenarioError("writing " + path + " failed (disk full?)");
}

// One grid per frame holding that frame's beads only: rows 0 .. beads-1 of the [frames, N, ...]
// datasets (the beads not yet poured come after, see trajectory.cpp), so ParaView shows each
// frame's true number of points. The rows are named by XDMF 3's HDF5 selection
// "file:dataset|start:stride:count:dataspace" (ParaView's Xdmf3 reader shows no points for an
// XDMF 2 HyperSlab item); the ids, which are the row numbers, serve as the vertex cells.
void write_xdmf(std::ostream& out, const std::vector<FrameView>& frames,
                const std::string& h5_name) {
  const std::size_t count = frames.size(), n = frames.back().beads;
  auto list = [](const std::vector<std::size_t>& v) {
    std::ostringstream o;
    for (std::size_t a = 0; a < v.size(); ++a) o << (a ? " " : "") << v[a];
    return o.str();
  };
  // Rows 0 .. beads-1 of frame f of a [frames, N, width] dataset (width 0: [frames, N]), or of
  // an [N] dataset (not per frame).
  auto rows = [&](std::size_t f, std::size_t beads, const std::string& dataset, std::size_t width,
                  bool per_frame, const char* type) {
    std::vector<std::size_t> start, take, space, result;
    if (per_frame) start.push_back(f), take.push_back(1), space.push_back(count);
    start.push_back(0), take.push_back(beads), space.push_back(n), result.push_back(beads);
    if (width)
      start.push_back(0), take.push_back(width), space.push_back(width), result.push_back(width);
    const std::vector<std::size_t> stride(start.size(), 1);
    std::ostringstream o;
    o << "     <DataItem Dimensions=\"" << list(result) << "\" " << type
      << " Precision=\"8\" Format=\"HDF\">" << h5_name << ":/particles/grains/" << dataset << "|"
      << list(start) << ":" << list(stride) << ":" << list(take) << ":" << list(space)
      << "</DataItem>\n";
    return o.str();
  };
  const char* real = "NumberType=\"Float\"";
  const char* integer = "NumberType=\"Int\"";
  out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      << "  <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  out.precision(12);  // frame times apart in the file stay apart in ParaView
  for (std::size_t f = 0; f < count; ++f) {
    const std::size_t beads = frames[f].beads;
    if (beads == 0) continue;  // a frame before the first bead: no points to show
    out << "   <Grid Name=\"frame" << f << "\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << frames[f].time << "\"/>\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << beads
        << "\" NodesPerElement=\"1\">\n"
        << rows(f, beads, "id/value", 0, true, integer) << "    </Topology>\n"
        << "    <Geometry GeometryType=\"XYZ\">\n"
        << rows(f, beads, "position/value", 3, true, real) << "    </Geometry>\n"
        << "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n"
        << rows(f, beads, "velocity/value", 3, true, real) << "    </Attribute>\n"
        << "    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
        << rows(f, beads, "radius", 0, false, real) << "    </Attribute>\n"
        << "    <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">\n"
        << rows(f, beads, "id/value", 0, true, integer) << "    </Attribute>\n   </Grid>\n";
  }
  out << "  </Grid>\n </Domain>\n</Xdmf>\n";
}

}  // namespace

namespace detail {

// The sidecars of `run_path` under the temporary names `files` gives them.
void write_sidecars_to(Temporaries& files, const std::string& run_path, const Protocol& protocol) {
  const std::vector<FrameView> frames = protocol.frames();
  if (frames.empty()) return;
  const std::string h5_name = fs::path(run_path).filename().string();
  const std::string xdmf = sidecar_path(run_path, ".xdmf");
  write_text(files.add(xdmf), xdmf, [&](std::ostream& out) { write_xdmf(out, frames, h5_name); });
  const double radius = protocol.scenario().silo_radius;
  const std::string dump = sidecar_path(run_path, ".dump");
  write_text(files.add(dump), dump, [&](std::ostream& out) {
    out.precision(10);
    Particles scratch;
    for (const FrameView& fr : frames) {
      const Particles& p = protocol.frame_particles(fr, scratch);
      double top = 0.0;
      for (const Vec3& x : p.position) top = std::max(top, x.z());
      out << "ITEM: TIMESTEP\n"
          << fr.step << "\nITEM: NUMBER OF ATOMS\n"
          << p.size() << "\nITEM: BOX BOUNDS ff ff ff\n"
          << -radius << " " << radius << "\n"
          << -radius << " " << radius << "\n0 " << top + 1.0
          << "\nITEM: ATOMS id type x y z vx vy vz radius\n";
      std::vector<std::size_t> order(p.size());
      for (std::size_t i = 0; i < p.size(); ++i) order[i] = i;
      std::sort(order.begin(), order.end(),
                [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
      for (std::size_t i : order)
        out << p.id[i] + 1 << " 1 " << p.position[i].x() << " " << p.position[i].y() << " "
            << p.position[i].z() << " " << p.velocity[i].x() << " " << p.velocity[i].y() << " "
            << p.velocity[i].z() << " " << p.radius[i] << "\n";
    }
  });
}

}  // namespace detail

void write_sidecars(const std::string& run_path, const Protocol& protocol, bool overwrite) {
  check_output_path(sidecar_path(run_path, ".xdmf"), overwrite);
  check_output_path(sidecar_path(run_path, ".dump"), overwrite);
  detail::Temporaries files;
  detail::write_sidecars_to(files, run_path, protocol);
  files.commit();
}

}  // namespace siloscope::dem
