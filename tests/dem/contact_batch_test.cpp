// The force loop's lane kernel against the scalar contact law, bit for bit, for every instruction
// set this machine runs (contact_batch.hpp).
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "siloscope/dem/contact_batch.hpp"

using namespace siloscope::dem;

namespace {

struct Contact {
  Vec3 separation, velocity, spin_row, spin_partner, shear;
  double radius_row, radius_partner, mass_row, mass_partner;
};

// Touching pairs of unequal beads with random motion and history; a third start with no
// history, a third with one large enough to slide. With `open_every` > 0, every open_every-th
// pair is open instead (its gap up to 3% of a_i + a_j), with a history (the step it opened).
std::vector<Contact> random_contacts(int count, int open_every = 0) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0), radius(0.4, 0.6), mass(0.5, 2.0),
      closeness(0.97, 0.9999), gap(1.0001, 1.03);
  std::vector<Contact> contacts;
  for (int q = 0; q < count; ++q) {
    Contact c;
    c.radius_row = radius(rng);
    c.radius_partner = radius(rng);
    c.mass_row = mass(rng);
    c.mass_partner = mass(rng);
    const Vec3 direction = Vec3(u(rng), u(rng), u(rng)).normalized();
    const bool open = open_every > 0 && q % open_every == open_every - 1;
    c.separation = (open ? gap(rng) : closeness(rng)) * (c.radius_row + c.radius_partner) * direction;
    c.velocity = 0.3 * Vec3(u(rng), u(rng), u(rng));
    c.spin_row = Vec3(u(rng), u(rng), u(rng));
    c.spin_partner = Vec3(u(rng), u(rng), u(rng));
    const double history = open || q % 3 == 1 ? 1e-5 : q % 3 == 0 ? 0.0 : 0.1;
    c.shear = history * Vec3(u(rng), u(rng), u(rng));
    contacts.push_back(c);
  }
  return contacts;
}

// The force loop's contact geometry, written out with Eigen, then the scalar law.
struct Expected {
  Vec3 force, shear, torque_on_partner, torque_arm_row;
  double partner_lever;  // (a_j - h)/r
  bool sliding;
};
Expected scalar_law(const ContactParameters& law, const Contact& p, double dt) {
  const double r = std::sqrt(p.separation.squaredNorm());
  ContactState c;
  c.normal = p.separation / r;
  c.overlap = p.radius_row + p.radius_partner - r;
  const double h = 0.5 * c.overlap;
  c.relative_velocity =
      p.velocity - ((p.radius_row - h) * p.spin_row + (p.radius_partner - h) * p.spin_partner).cross(c.normal);
  c.hertz_diameter = p.radius_row + p.radius_partner;
  c.effective_mass = p.mass_row * p.mass_partner / (p.mass_row + p.mass_partner);
  const ContactForce f = hertz_history_force(law, c, p.shear, dt);
  const Vec3 axis = c.normal.cross(f.tangential_force);
  return {f.normal_force + f.tangential_force, f.shear, (p.radius_partner - h) * axis,
          (p.radius_row - h) * axis, (p.radius_partner - h) / r, f.sliding};
}

bool touches(const Contact& c) { return c.separation.norm() < c.radius_row + c.radius_partner; }

// The contacts' histories in lanes, as a contact list keeps them.
ShearLanes history_of(const std::vector<Contact>& contacts) {
  ShearLanes history;
  history.assign(contacts.size());
  for (std::size_t q = 0; q < contacts.size(); ++q) history.set(q, contacts[q].shear);
  return history;
}

}  // namespace

// An open pair of the contact list gets no force or torque, and its history is deleted (the
// force loop no longer tests the pairs itself); the touching ones, the law's bits.
TEST(ContactBatch, EveryInstructionSetGivesTheScalarLawsBits) {
  // gamma_t > 0, so that the dashpot enters the force and the reset of a sliding contact.
  const ContactParameters law{2e5, 2e5 * 2 / 7, 50, 30, 0.4};
  const double dt = 1e-4;
  const std::vector<Contact> contacts = random_contacts(61, 5);  // not a whole number of vectors
  int sliding = 0, open = 0;
  for (const Contact& c : contacts) {
    if (touches(c)) {
      sliding += scalar_law(law, c, dt).sliding;
    } else {
      ASSERT_NE(c.shear, Vec3::Zero());
      ++open;
    }
  }
  ASSERT_GT(sliding, 5);  // both branches of the Coulomb cap are exercised
  ASSERT_LT(sliding, 45);
  ASSERT_EQ(open, 12);

  int tested = 0;
  for (KernelIsa isa : {KernelIsa::kBaseline, KernelIsa::kAvx2, KernelIsa::kAvx512}) {
    if (!kernel_isa_available(isa)) continue;
    ++tested;
    SCOPED_TRACE(std::string(kernel_isa_name(isa)));
    ContactBatch batch(isa);
    batch.reset(contacts.size());
    for (const Contact& c : contacts)
      batch.add(c.separation, c.velocity, c.spin_row, c.spin_partner, c.radius_row,
                c.radius_partner, c.mass_row, c.mass_partner);
    ShearLanes history = history_of(contacts);
    batch.evaluate(law, dt, history.block_at(0));
    for (std::size_t q = 0; q < contacts.size(); ++q) {
      if (!touches(contacts[q])) {
        EXPECT_EQ(batch.get(kForce, q), Vec3::Zero()) << "contact " << q;
        EXPECT_EQ(history.get(q), Vec3::Zero()) << "contact " << q;
        EXPECT_EQ(batch.get(kTorqueArmRow, q), Vec3::Zero()) << "contact " << q;
        EXPECT_EQ(batch.get(kTorquePartner, q), Vec3::Zero()) << "contact " << q;
        continue;
      }
      const Expected e = scalar_law(law, contacts[q], dt);
      // Exact equality: lanes round as the scalar code does.
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_EQ(batch.get(kForce, q)[axis], e.force[axis]) << "contact " << q;
        EXPECT_EQ(history.get(q)[axis], e.shear[axis]) << "contact " << q;
        EXPECT_EQ(batch.get(kTorqueArmRow, q)[axis], e.torque_arm_row[axis]) << "contact " << q;
      }
      // The torque on j (with its sign changed) as lever (x_i - x_j) x F, bit for bit as written
      // with Eigen, and (a_j - h) n x F_t up to rounding.
      const Vec3 torque_on_partner = e.partner_lever * contacts[q].separation.cross(e.force);
      for (int axis = 0; axis < 3; ++axis)
        EXPECT_EQ(batch.get(kTorquePartner, q)[axis], torque_on_partner[axis]) << "contact " << q;
      EXPECT_LT((torque_on_partner - e.torque_on_partner).norm(), 1e-12 * (1.0 + e.torque_on_partner.norm()))
          << "contact " << q;
    }
  }
  EXPECT_GE(tested, 1);
}

// The kernel writes the histories of its contacts' blocks of lanes only: a contact list pads
// each block of rows to whole blocks, and the next block (another thread's, maybe) is untouched.
TEST(ContactBatch, HistoriesPastTheLastBlockOfLanesAreUntouched) {
  const ContactParameters law{2e5, 2e5 * 2 / 7, 50, 30, 0.4};
  const std::vector<Contact> contacts = random_contacts(5);
  for (KernelIsa isa : {KernelIsa::kBaseline, KernelIsa::kAvx2, KernelIsa::kAvx512}) {
    if (!kernel_isa_available(isa)) continue;
    SCOPED_TRACE(std::string(kernel_isa_name(isa)));
    ShearLanes history;
    history.assign(2 * kContactBlock);
    const Vec3 sentinel(1.25, -2.5, 3.75);
    for (std::size_t q = 0; q < 2 * kContactBlock; ++q) history.set(q, q < contacts.size() ? contacts[q].shear : sentinel);
    ContactBatch batch(isa);
    batch.reset(2 * kContactBlock);  // room for two blocks, five contacts in it
    for (const Contact& c : contacts)
      batch.add(c.separation, c.velocity, c.spin_row, c.spin_partner, c.radius_row,
                c.radius_partner, c.mass_row, c.mass_partner);
    batch.evaluate(law, 1e-4, history.block_at(0));
    EXPECT_NE(history.get(1), contacts[1].shear);  // evaluated
    for (std::size_t q = kContactBlock; q < 2 * kContactBlock; ++q) EXPECT_EQ(history.get(q), sentinel) << "lane " << q;
  }
}

TEST(ContactBatch, KernelNamesAreCheckedAgainstTheMachine) {
  EXPECT_EQ(kernel_isa_from_name("baseline"), KernelIsa::kBaseline);
  try {
    kernel_isa_from_name("avx3");
    FAIL() << "an unknown kernel name was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("choose baseline, avx2 or avx512"), std::string::npos);
  }
  for (KernelIsa isa : {KernelIsa::kAvx2, KernelIsa::kAvx512}) {
    const std::string name(kernel_isa_name(isa));
    if (kernel_isa_available(isa)) {
      EXPECT_EQ(kernel_isa_from_name(name), isa);
    } else {
      EXPECT_THROW(kernel_isa_from_name(name), std::runtime_error);
    }
  }
}

// Equal beads (radius 0.5, mass 1) added without sizes give the bits of the same contacts added
// with them, for every instruction set: the kernel's broadcast sizes and effective mass round as
// the loaded ones do.
TEST(ContactBatch, EqualBeadsWithoutSizesGiveTheSameBits) {
  const ContactParameters law{2e5, 2e5 * 2 / 7, 50, 30, 0.4};
  const double dt = 1e-4;
  std::vector<Contact> contacts = random_contacts(29);
  for (Contact& c : contacts) {
    c.separation *= 1.0 / (c.radius_row + c.radius_partner);
    c.radius_row = c.radius_partner = 0.5;
    c.mass_row = c.mass_partner = 1.0;
  }
  const EqualBeads equal{0.5, 1.0};
  for (KernelIsa isa : {KernelIsa::kBaseline, KernelIsa::kAvx2, KernelIsa::kAvx512}) {
    if (!kernel_isa_available(isa)) continue;
    SCOPED_TRACE(std::string(kernel_isa_name(isa)));
    ContactBatch sized(isa), unsized(isa);
    sized.reset(contacts.size());
    unsized.reset(contacts.size(), &equal);
    for (const Contact& c : contacts) {
      sized.add(c.separation, c.velocity, c.spin_row, c.spin_partner, c.radius_row,
                c.radius_partner, c.mass_row, c.mass_partner);
      unsized.add_equal(c.separation, c.velocity, c.spin_row, c.spin_partner);
    }
    ShearLanes sized_history = history_of(contacts), unsized_history = history_of(contacts);
    sized.evaluate(law, dt, sized_history.block_at(0));
    unsized.evaluate(law, dt, unsized_history.block_at(0));
    for (std::size_t q = 0; q < contacts.size(); ++q) {
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_EQ(unsized.get(kForce, q)[axis], sized.get(kForce, q)[axis]) << "contact " << q;
        EXPECT_EQ(unsized_history.get(q)[axis], sized_history.get(q)[axis]) << "contact " << q;
        EXPECT_EQ(unsized.get(kTorqueArmRow, q)[axis], sized.get(kTorqueArmRow, q)[axis]) << "contact " << q;
      }
      for (int axis = 0; axis < 3; ++axis)
        EXPECT_EQ(unsized.get(kTorquePartner, q)[axis], sized.get(kTorquePartner, q)[axis]) << "contact " << q;
      // And the results are not trivially equal: every contact here touches and pushes.
      EXPECT_GT(sized.get(kForce, q).norm(), 0.0) << "contact " << q;
    }
  }
}
