// Packings from LAMMPS: the fixtures in tests/data/lammps were written by a real LAMMPS run
// (make_fixtures.in) of one settled state, once as a data file and once as two dumps, so the
// readers are checked against each other, and the imported packing against a dem run.
#include <gtest/gtest.h>

#include "error_text.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "siloscope/dem/packing_import.hpp"
#include "siloscope/dem/protocol.hpp"
#include "siloscope/dem/run_file.hpp"
#include "siloscope/dem/scenario.hpp"

using namespace siloscope::dem;
using siloscope::testing::error_text;
namespace fs = std::filesystem;

namespace {

const std::string kData = SILOSCOPE_TEST_DATA_DIR "/lammps/";

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("siloscope_import_" + name + "_" + std::to_string(::getpid()) + ".h5"))
      .string();
}

}  // namespace

TEST(Import, DataFileAndDumpOfOneStateAgreeBeadByBead) {
  const ForeignPacking data = read_foreign_packing(kData + "packing.data", PackingFormat::LammpsData);
  const ForeignPacking dump = read_foreign_packing(kData + "packing.dump", PackingFormat::LammpsDump);
  ASSERT_GT(data.id.size(), 40u);
  ASSERT_EQ(data.id.size(), dump.id.size());
  EXPECT_TRUE(data.has_velocity && data.has_angular_velocity);
  EXPECT_TRUE(dump.has_velocity && dump.has_angular_velocity);
  for (std::size_t i = 0; i < data.id.size(); ++i) {
    ASSERT_EQ(data.id[i], dump.id[i]);
    if (i > 0) {
      ASSERT_LT(data.id[i - 1], data.id[i]) << "beads are ordered by id";
    }
    // write_data and write_dump print the same doubles with 16 and 17 significant digits.
    EXPECT_NEAR((data.position[i] - dump.position[i]).norm(), 0.0, 1e-14) << "id " << data.id[i];
    EXPECT_NEAR((data.velocity[i] - dump.velocity[i]).norm(), 0.0, 1e-14) << "id " << data.id[i];
    EXPECT_NEAR((data.angular_velocity[i] - dump.angular_velocity[i]).norm(), 0.0, 1e-13) << "id " << data.id[i];
    EXPECT_DOUBLE_EQ(data.radius[i], dump.radius[i]);
    EXPECT_DOUBLE_EQ(data.radius[i], 0.5);  // make_fixtures.in: `set type 1 diameter 1.0`
  }
  EXPECT_GT(dump.timestep, 0);
}

TEST(Import, DumpWithoutVelocitiesGivesBeadsAtRestAndSaysSo) {
  const ForeignPacking full = read_foreign_packing(kData + "packing.dump", PackingFormat::LammpsDump);
  const ForeignPacking bare = read_foreign_packing(kData + "packing_positions.dump", PackingFormat::LammpsDump);
  EXPECT_FALSE(bare.has_velocity);
  EXPECT_FALSE(bare.has_angular_velocity);
  ASSERT_EQ(bare.id.size(), full.id.size());
  for (std::size_t i = 0; i < bare.id.size(); ++i) {
    EXPECT_EQ(bare.velocity[i], Vec3::Zero());
    EXPECT_EQ(bare.angular_velocity[i], Vec3::Zero());
    EXPECT_EQ(bare.position[i], full.position[i]);
    EXPECT_DOUBLE_EQ(bare.radius[i], full.radius[i]);  // from its `diameter` column
  }
}

TEST(Import, LiggghtsDumpInSiUnitsComesInUnitsOfTheBead) {
  // tests/data/liggghts/make_fixture.in: beads of d = 2 mm on a simple cubic lattice of
  // 2.6 mm (1.3 d) in x and y, settled in columns on the floor, g = 9.81 m/s^2.
  const ForeignPacking p = read_foreign_packing(SILOSCOPE_TEST_DATA_DIR "/liggghts/packing.dump", PackingFormat::LiggghtsDump);
  ASSERT_GT(p.id.size(), 50u);
  const std::string out = temp_path("liggghts");
  const ImportReport report = import_packing(p, {0.002, 9.81}, 3.0, "liggghts", out, true);
  EXPECT_DOUBLE_EQ(report.diameter_min, 1.0);
  EXPECT_DOUBLE_EQ(report.diameter_max, 1.0);
  const SimulationState s = read_final_state(out);
  std::size_t on_floor = 0;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    const Vec3& x = s.particles.position[i];
    for (double c : {x.x(), x.y()}) EXPECT_NEAR(c / 1.3, std::round(c / 1.3), 1e-9) << "bead " << i;
    if (x.z() < 1.0) {
      ++on_floor;
      EXPECT_GT(x.z(), 0.49);  // resting on the floor: the centre one radius up, less the overlap
      EXPECT_LE(x.z(), 0.5);
    }
    EXPECT_LT(s.particles.velocity[i].norm(), 1e-6);  // settled, in sqrt(g d)
  }
  EXPECT_GE(on_floor, 9u);  // the lattice's bottom layer
  fs::remove(out);
}

TEST(Import, BeadOutsideTheSiloIsRefusedByItsId) {
  const ForeignPacking p = read_foreign_packing(kData + "packing.data", PackingFormat::LammpsData);
  // The bead that reaches furthest out names itself when the silo is narrower than the packing.
  std::size_t outer = 0;
  double reach = 0.0;
  for (std::size_t i = 0; i < p.id.size(); ++i) {
    const double r = std::hypot(p.position[i].x(), p.position[i].y()) + p.radius[i];
    if (r > reach) reach = r, outer = i;
  }
  const std::string out = temp_path("outside");
  const std::string message =
      error_text([&] { import_packing(p, {}, reach - 0.2, "packing.data", out, true); });
  // Every bead beyond the narrow wall is refused; the first in id order is named.
  std::int64_t first_outside = -1;
  for (std::size_t i = 0; i < p.id.size() && first_outside < 0; ++i)
    if (std::hypot(p.position[i].x(), p.position[i].y()) + p.radius[i] > reach - 0.2 + 0.05)
      first_outside = p.id[i];
  EXPECT_NE(message.find("bead id " + std::to_string(first_outside) + " lies outside the silo"), std::string::npos)
      << message << " (outermost bead id " << p.id[outer] << ")";
  EXPECT_FALSE(fs::exists(out));
  // The fixture's own silo, R = 3, holds every bead.
  EXPECT_EQ(error_text([&] { import_packing(p, {}, 3.0, "packing.data", out, true); }), "");
  fs::remove(out);
}

TEST(Import, BeadBelowTheFloorIsRefusedByItsId) {
  ForeignPacking p = read_foreign_packing(kData + "packing.data", PackingFormat::LammpsData);
  p.position[3].z() = 0.3;  // 0.2 d into the floor: deeper than a settled contact
  const std::string message = error_text([&] { import_packing(p, {}, 3.0, "x", temp_path("floor"), true); });
  EXPECT_NE(message.find("bead id " + std::to_string(p.id[3]) + " lies below the floor"), std::string::npos)
      << message;
}

TEST(Import, UnitsAreConvertedAndThePackingReadsBack) {
  const ForeignPacking p = read_foreign_packing(kData + "packing.data", PackingFormat::LammpsData);
  // The same beads as if the file were in millimetres of beads 2 mm wide with g = 9810 mm/s^2.
  ForeignPacking mm = p;
  const double length = 2.0, gravity = 9810.0, speed = std::sqrt(gravity * length);
  for (std::size_t i = 0; i < mm.id.size(); ++i) {
    mm.position[i] *= length;
    mm.radius[i] *= length;
    mm.velocity[i] *= speed;
    mm.angular_velocity[i] *= speed / length;
  }
  const std::string out = temp_path("units");
  const ImportReport report = import_packing(mm, {length, gravity}, 3.0, "mm", out, true);
  EXPECT_EQ(report.beads, p.id.size());
  EXPECT_DOUBLE_EQ(report.diameter_min, 1.0);
  EXPECT_DOUBLE_EQ(report.diameter_max, 1.0);
  const SimulationState s = read_final_state(out);
  ASSERT_EQ(s.particles.size(), p.id.size());
  for (std::size_t i = 0; i < p.id.size(); ++i) {
    EXPECT_NEAR((s.particles.position[i] - p.position[i]).norm(), 0.0, 1e-13);
    EXPECT_NEAR((s.particles.velocity[i] - p.velocity[i]).norm(), 0.0, 1e-12);
    EXPECT_NEAR((s.particles.angular_velocity[i] - p.angular_velocity[i]).norm(), 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(s.particles.radius[i], 0.5);
    EXPECT_DOUBLE_EQ(s.particles.mass[i], 1.0);  // one grain density: m = 1 for d = 1
  }
  fs::remove(out);
}

TEST(Import, ExistingOutputIsKeptWithoutForce) {
  const ForeignPacking p = read_foreign_packing(kData + "packing.data", PackingFormat::LammpsData);
  const std::string out = temp_path("exists");
  import_packing(p, {}, 3.0, "packing.data", out, true);
  const auto before = fs::last_write_time(out);
  EXPECT_NE(error_text([&] { import_packing(p, {}, 3.0, "packing.data", out, false); }).find("--force"),
            std::string::npos);
  EXPECT_EQ(fs::last_write_time(out), before);
  fs::remove(out);
}

TEST(Import, MalformedFilesNameTheLine) {
  const std::string bad = temp_path("bad");
  {
    std::ofstream f(bad);
    f << "LAMMPS data file\n\n3 atoms\n1 atom types\n\nAtoms # sphere\n\n1 1 1 1.9 0 0 0.5\n2 1 1 1.9 x 0 1.5\n";
  }
  EXPECT_NE(error_text([&] { read_foreign_packing(bad, PackingFormat::LammpsData); }).find(bad + ":9: 'x' is not a number"),
            std::string::npos);
  {
    std::ofstream f(bad);
    f << "LAMMPS data file\n\n1 atoms\n\nAtoms # atomic\n\n1 1 0 0 0.5\n";
  }
  EXPECT_NE(error_text([&] { read_foreign_packing(bad, PackingFormat::LammpsData); }).find("atom_style atomic"),
            std::string::npos);
  {
    std::ofstream f(bad);
    f << "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
         "ITEM: ATOMS id x y z\n1 0 0 0.5\n2 0 0 1.5\n";
  }
  EXPECT_NE(error_text([&] { read_foreign_packing(bad, PackingFormat::LiggghtsDump); }).find("neither 'radius' nor 'diameter'"),
            std::string::npos);
  fs::remove(bad);
}

TEST(Import, ImportedPackingRunsAsLammpsRunsIt) {
  // make_fixtures.in reads packing.data back into LAMMPS (every tangential spring released, as
  // here) and runs 2000 steps with the same contact law in LAMMPS's convention: dem, started
  // from the imported file, must put every bead where LAMMPS did. A bead read with the wrong
  // radius, unit, velocity or spin would be off by far more.
  const ForeignPacking p = read_foreign_packing(kData + "packing.data", PackingFormat::LammpsData);
  const ForeignPacking lammps =
      read_foreign_packing(kData + "packing_after_0.2tau.dump", PackingFormat::LammpsDump);
  const std::string out = temp_path("run");
  import_packing(p, {}, 3.0, "packing.data", out, true);
  Protocol run(Scenario::resolve("", "import test",
                                 {"particles.count=" + std::to_string(p.id.size()), "silo.radius=3",
                                  "initial.packing=" + out, "settle.max_time=0.2",
                                  "motion.wall=none"}));
  run.run();
  ASSERT_EQ(run.simulation().step_index(), 2000);
  const Particles& q = run.simulation().particles();
  ASSERT_EQ(q.size(), lammps.id.size());
  double largest = 0.0, moved = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const std::size_t k = static_cast<std::size_t>(q.id[i]);  // import order = id order
    largest = std::max(largest, (q.position[i] - lammps.position[k]).norm());
    moved = std::max(moved, (lammps.position[k] - p.position[k]).norm());
  }
  EXPECT_GT(moved, 1e-3) << "the beads slip in 0.2 tau, so the comparison means something";
  // Not to round-off: the beads slip as their released springs load again, and dem's lever arm
  // is a - delta/2 where LAMMPS's is a (docs/physics.md), which changes that slip at the percent
  // level. A bead read with the wrong radius, length unit or order would be off by the order of
  // a diameter; one read into the wrong silo, by its overlap with the wall.
  EXPECT_LT(largest, 0.05 * moved) << "largest distance between dem's and LAMMPS's bead, d; largest motion " << moved;
  std::printf("largest motion %.3g d, largest dem-LAMMPS distance %.3g d\n", moved, largest);
  fs::remove(out);
}
