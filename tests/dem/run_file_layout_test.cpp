// The trajectory's layout in the run file follows H5MD 1.1: box@dimension a scalar, units on the
// particle data, beads not yet poured marked by the fill value of a time-dependent id; the XDMF
// sidecar shows each frame's poured beads only; a resume reads this layout and the older one.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "siloscope/dem/hdf5_file.hpp"
#include "siloscope/dem/run_file.hpp"

using namespace siloscope::dem;
namespace fs = std::filesystem;

namespace {

// Poured in three batches of 40, with frames every 0.5 tau: the early frames hold 40 or 80.
Scenario poured_in_batches() {
  return Scenario::resolve(
      "", "run file layout test",
      {"particles.count=120", "silo.radius=2.5", "pour.volume_fraction=0.2", "pour.batch_size=40",
       "settle.max_time=2", "output.frame_interval=0.5"});
}

std::string temp_dir() {
  const fs::path dir =
      fs::temp_directory_path() / ("siloscope_layout_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir.string();
}

class RunFileLayout : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    protocol_ = new Protocol(poured_in_batches());
    protocol_->run();
    path_ = temp_dir() + "/run.h5";
    write_outputs(path_, *protocol_, true);
  }
  static void TearDownTestSuite() {
    delete protocol_;
    fs::remove_all(fs::path(path_).parent_path());
  }
  // Per frame, how many rows of /particles/grains/id/value are not the fill value.
  static std::vector<std::size_t> present_per_frame(const h5::File& f, std::size_t* n = nullptr) {
    std::vector<hsize_t> shape;
    const std::vector<std::int64_t> ids = f.read_ints("/particles/grains/id/value", &shape);
    const std::int64_t absent = f.int_fill_value("/particles/grains/id/value").value();
    std::vector<std::size_t> out(shape.at(0), 0);
    for (std::size_t k = 0; k < shape[0]; ++k)
      for (std::size_t row = 0; row < shape[1]; ++row) out[k] += ids[k * shape[1] + row] != absent;
    if (n) *n = shape[1];
    return out;
  }
  static Protocol* protocol_;
  static std::string path_;
};
Protocol* RunFileLayout::protocol_ = nullptr;
std::string RunFileLayout::path_;

}  // namespace

TEST_F(RunFileLayout, BoxDimensionIsAScalarAttribute) {
  const h5::File f = h5::File::open_read(path_);
  const hid_t attribute =
      H5Aopen_by_name(f.id(), "/particles/grains/box", "dimension", H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(attribute, 0);
  const hid_t space = H5Aget_space(attribute);
  EXPECT_EQ(H5Sget_simple_extent_type(space), H5S_SCALAR);
  H5Sclose(space);
  H5Aclose(attribute);
  EXPECT_EQ(f.read_ints_attribute("/particles/grains/box", "dimension"),
            std::vector<std::int64_t>{3});
  EXPECT_EQ(f.read_strings_attribute("/particles/grains/box", "boundary"),
            (std::vector<std::string>{"none", "none", "none"}));
}

TEST_F(RunFileLayout, ParticleDataCarryTheirUnits) {
  const h5::File f = h5::File::open_read(path_);
  const std::string g = "/particles/grains/";
  for (const auto& [dataset, unit] :
       std::vector<std::pair<std::string, std::string>>{{"position/value", "d"},
                                                        {"velocity/value", "d/tau"},
                                                        {"angular_velocity/value", "1/tau"},
                                                        {"position/time", "tau"},
                                                        {"id/time", "tau"},
                                                        {"radius", "d"},
                                                        {"mass", "m"}}) {
    ASSERT_TRUE(f.has_attribute(g + dataset, "unit")) << dataset;
    EXPECT_EQ(f.read_string_attribute(g + dataset, "unit"), unit) << dataset;
  }
  EXPECT_EQ(f.read_ints_attribute("/h5md/creator", "run_file_format"),
            std::vector<std::int64_t>{kRunFileFormat});
}

TEST_F(RunFileLayout, IdFillValueMarksTheBeadsNotYetPoured) {
  const h5::File f = h5::File::open_read(path_);
  ASSERT_EQ(f.int_fill_value("/particles/grains/id/value"), std::optional<std::int64_t>(-1));
  std::vector<hsize_t> shape;
  const std::vector<std::int64_t> ids = f.read_ints("/particles/grains/id/value", &shape);
  const std::vector<double> position = f.read_doubles("/particles/grains/position/value");
  const std::vector<FrameView> frames = protocol_->frames();
  ASSERT_EQ(shape, (std::vector<hsize_t>{frames.size(), 120}));
  // The first frame is taken while pouring: one batch in, two to come.
  ASSERT_EQ(frames.front().beads, 40u);
  Particles scratch;
  const Particles& first = protocol_->frame_particles(frames.front(), scratch);
  for (std::size_t row = 0; row < 120; ++row) {
    if (row < 40) {
      EXPECT_EQ(ids[row], static_cast<std::int64_t>(row));
      std::size_t i = 0;
      while (first.id[i] != static_cast<std::int64_t>(row)) ++i;
      EXPECT_EQ(position[3 * row + 2], first.position[i].z()) << "bead " << row;
    } else {
      EXPECT_EQ(ids[row], -1) << "row " << row << " of the first frame";
    }
  }
  for (double x : position) ASSERT_FALSE(std::isnan(x));  // no NaN marks any more
  // The last frame holds every bead.
  for (std::size_t row = 0; row < 120; ++row)
    EXPECT_EQ(ids[(shape[0] - 1) * 120 + row], static_cast<std::int64_t>(row));
}

TEST_F(RunFileLayout, XdmfPointCountPerFrameIsTheNumberOfPresentBeads) {
  const h5::File f = h5::File::open_read(path_);
  std::size_t n = 0;
  const std::vector<std::size_t> present = present_per_frame(f, &n);
  std::ifstream in(sidecar_path(path_, ".xdmf"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string xdmf = text.str();
  // Per frame: the points, and the rows its geometry reads (XDMF 3:
  // file:dataset|start:stride:count:space).
  const std::regex grid(
      R"re(<Grid Name="frame(\d+)"[^>]*>\s*<Time Value="[^"]*"/>\s*<Topology TopologyType="Polyvertex" NumberOfElements="(\d+)"[^]*?<Geometry GeometryType="XYZ">\s*<DataItem Dimensions="(\d+) 3"[^>]*>[^<|]*/position/value\|(\d+) 0 0:1 1 1:1 (\d+) 3:(\d+) (\d+) 3<)re");
  std::vector<std::size_t> counts;
  for (auto it = std::sregex_iterator(xdmf.begin(), xdmf.end(), grid); it != std::sregex_iterator();
       ++it) {
    const std::size_t k = counts.size();
    EXPECT_EQ(std::stoul((*it)[1]), k);
    EXPECT_EQ((*it)[2], (*it)[3]) << "frame " << k << ": points and geometry rows differ";
    EXPECT_EQ(std::stoul((*it)[4]), k) << "frame " << k << " reads another frame's rows";
    EXPECT_EQ((*it)[2], (*it)[5]) << "frame " << k;
    EXPECT_EQ(std::stoul((*it)[6]), present.size());
    EXPECT_EQ(std::stoul((*it)[7]), n);
    counts.push_back(std::stoul((*it)[2]));
  }
  EXPECT_EQ(counts, present);
  EXPECT_LT(counts.front(), n);  // an early frame shows fewer points than the full column
  // The dump sidecar (written from the frames themselves) agrees.
  std::ifstream dump(sidecar_path(path_, ".dump"));
  std::vector<std::size_t> atoms;
  for (std::string line; std::getline(dump, line);)
    if (line == "ITEM: NUMBER OF ATOMS" && std::getline(dump, line))
      atoms.push_back(std::stoul(line));
  EXPECT_EQ(atoms, present);
}

// A checkpoint taken while pouring resumes with the frames recorded so far, from this layout and
// from the one before it (NaN rows for the beads not yet poured, a time-independent id).
TEST(RunFileLayoutResume, CheckpointFramesReadBackFromBothLayouts) {
  const std::string dir = temp_dir();
  const std::string checkpoint = dir + "/pouring.h5.checkpoint",
                    old_layout = dir + "/old.h5.checkpoint";
  Protocol first(poured_in_batches());
  first.set_checkpoint_writer([&](const Protocol& p) { write_run_file(checkpoint, p, true); }, 0.0);
  first.set_stop_time(1.2);
  EXPECT_THROW(first.run(), Interrupted);
  fs::copy_file(checkpoint, old_layout);
  {
    h5::File f = h5::File::open_write(old_layout);
    const std::string g = "/particles/grains";
    std::vector<hsize_t> shape;
    std::vector<double> position = f.read_doubles(g + "/position/value", &shape);
    const std::vector<std::int64_t> ids = f.read_ints(g + "/id/value");
    for (std::size_t row = 0; row < ids.size(); ++row)
      if (ids[row] == kAbsentId)
        for (int c = 0; c < 3; ++c) position[3 * row + c] = NAN;
    f.remove(g + "/position/value");
    f.write(g + "/position/value", position, shape, true);
    f.remove(g + "/id");
    std::vector<std::int64_t> all(shape[1]);
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<std::int64_t>(i);
    f.write(g + "/id", all, {shape[1]}, true);
    f.close();
  }
  const std::vector<FrameView> recorded = first.frames();
  ASSERT_GE(recorded.size(), 2u);
  ASSERT_LT(recorded.front().beads, 120u);  // taken while pouring
  for (const std::string& path : {checkpoint, old_layout}) {
    const Protocol resumed = resume_protocol(path);
    const std::vector<FrameView> frames = resumed.frames();
    ASSERT_EQ(frames.size(), recorded.size()) << path;
    Particles sa, sb;
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const Particles& x = first.frame_particles(recorded[k], sa);
      const Particles& y = resumed.frame_particles(frames[k], sb);
      ASSERT_EQ(y.size(), x.size()) << path << ", frame " << k;
      for (std::size_t i = 0; i < x.size(); ++i) {
        std::size_t j = 0;
        while (y.id.at(j) != x.id[i]) ++j;
        EXPECT_EQ(y.position[j], x.position[i]) << path << ", frame " << k;
        EXPECT_EQ(y.velocity[j], x.velocity[i]) << path << ", frame " << k;
        EXPECT_EQ(y.angular_velocity[j], x.angular_velocity[i]) << path << ", frame " << k;
        EXPECT_EQ(y.radius[j], x.radius[i]) << path << ", frame " << k;
      }
    }
  }
  fs::remove_all(dir);
}
