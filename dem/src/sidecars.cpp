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

}  // namespace

namespace detail {

// The sidecars of `run_path` under the temporary names `files` gives them.
void write_sidecars_to(Temporaries& files, const std::string& run_path, const Protocol& protocol) {
  const std::vector<FrameView> frames = protocol.frames();
  if (frames.empty()) return;
  const std::size_t n = frames.back().beads;
  const std::string h5_name = fs::path(run_path).filename().string();
  const std::string xdmf = sidecar_path(run_path, ".xdmf");
  write_text(files.add(xdmf), xdmf, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
        << "  <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    auto slab = [&](std::size_t f, const std::string& dataset) {
      std::ostringstream o;
      o << "     <DataItem ItemType=\"HyperSlab\" Dimensions=\"" << n << " 3\" Type=\"HyperSlab\">\n"
        << "      <DataItem Dimensions=\"3 3\" Format=\"XML\">" << f << " 0 0 1 1 1 1 " << n << " 3</DataItem>\n"
        << "      <DataItem Dimensions=\"" << frames.size() << " " << n << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
        << h5_name << ":/particles/grains/" << dataset << "/value</DataItem>\n     </DataItem>\n";
      return o.str();
    };
    for (std::size_t f = 0; f < frames.size(); ++f) {
      out << "   <Grid Name=\"frame" << f << "\" GridType=\"Uniform\">\n"
          << "    <Time Value=\"" << frames[f].time << "\"/>\n"
          << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
          << "    <Geometry GeometryType=\"XYZ\">\n" << slab(f, "position") << "    </Geometry>\n"
          << "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n"
          << slab(f, "velocity") << "    </Attribute>\n"
          << "    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
          << "     <DataItem Dimensions=\"" << n << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
          << h5_name << ":/particles/grains/radius</DataItem>\n    </Attribute>\n   </Grid>\n";
    }
    out << "  </Grid>\n </Domain>\n</Xdmf>\n";
  });
  const double radius = protocol.scenario().silo_radius;
  const std::string dump = sidecar_path(run_path, ".dump");
  write_text(files.add(dump), dump, [&](std::ostream& out) {
    out.precision(10);
    Particles scratch;
    for (const FrameView& fr : frames) {
      const Particles& p = protocol.frame_particles(fr, scratch);
      double top = 0.0;
      for (const Vec3& x : p.position) top = std::max(top, x.z());
      out << "ITEM: TIMESTEP\n" << fr.step << "\nITEM: NUMBER OF ATOMS\n" << p.size()
          << "\nITEM: BOX BOUNDS ff ff ff\n" << -radius << " " << radius << "\n" << -radius << " "
          << radius << "\n0 " << top + 1.0 << "\nITEM: ATOMS id type x y z vx vy vz radius\n";
      std::vector<std::size_t> order(p.size());
      for (std::size_t i = 0; i < p.size(); ++i) order[i] = i;
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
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
