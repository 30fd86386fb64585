// The force loop's contacts in lanes: the touching pairs of a block of rows, gathered into blocks
// of 8 contacts, field by field (an array of structures of arrays), evaluated by the contact law
// a SIMD vector at a time, and read back for the scatter. The kernel is compiled for several x86
// instruction sets and chosen at run time; all of them give the same bits (element-wise
// operations, no fused multiply-add).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "siloscope/dem/contact_law.hpp"

namespace siloscope::dem {

// Instruction sets the lane kernel is built for; kBaseline is the build's own target.
enum class KernelIsa { kBaseline, kAvx2, kAvx512 };
std::string_view kernel_isa_name(KernelIsa isa);
bool kernel_isa_available(KernelIsa isa);
// The named one ("baseline", "avx2", "avx512"); throws if unknown or unavailable here.
KernelIsa kernel_isa_from_name(std::string_view name);
// The widest available, unless the environment's SILOSCOPE_KERNEL names another (all give the
// same bits; the choice only changes the speed).
KernelIsa default_kernel_isa();

// Fields: 3-vectors occupy three consecutive arrays (x, y, z).
enum ContactField : std::size_t {
  kSeparation = 0,        // in: x_i - x_j
  kVelocity = 3,          // in: v_i - v_j
  kSpinRow = 6,           // in: w_i
  kSpinPartner = 9,       // in: w_j
  kShear = 12,            // in: history; out: updated history
  kRadiusRow = 15,        // in: a_i
  kRadiusPartner = 16,    // in: a_j
  kMassRow = 17,          // in: m_i
  kMassPartner = 18,      // in: m_j
  kForce = 19,            // out: force on i
  kTorquePartner = 22,    // out: (a_j - h)/r (x_i - x_j) x F, h = delta/2; the torque on j is minus it
  kTorqueArmRow = 25,     // out: (a_i - h) n x F_t; the torque on i is minus it
  kContactFieldCount = 28
};

// Beads all of one radius and mass (the paper's monodisperse packings): a batch then carries no
// radii or masses (their four fields are not written) and the kernel takes these, with the same
// bits as when every contact carries them.
struct EqualBeads {
  double radius, mass;
  // Particles::inertia's expression, so that the shared value has the per-bead bits.
  double inertia() const { return 0.4 * mass * radius * radius; }
};

// The batch's layout: blocks of kContactBlock contacts, each block all fields of its contacts,
// field by field (field f of contact q at values[contact_offset(q) + f * kContactBlock]). The
// blocks start on cache lines, so a vector of up to kContactBlock lanes is one aligned load, and
// the force loop reaches every field of a contact from one address with constant offsets (one
// register, not one per field).
inline constexpr std::size_t kContactBlock = 8;  // doubles in the widest vector (AVX-512)
inline constexpr std::size_t kContactBlockSize = kContactBlock * kContactFieldCount;  // doubles
constexpr std::size_t contact_offset(std::size_t q) {
  return q / kContactBlock * kContactBlockSize + q % kContactBlock;
}

// Evaluates contacts [0, count) of `values` (laid out as above). The last block's spare lanes
// hold whatever earlier contacts left (the storage is initialised once), and their results,
// possibly NaN, are never read. With `equal` non-null, kRadius* and kMass* are not read.
void evaluate_contacts(KernelIsa isa, const ContactParameters& law, double dt, double* values,
                       std::size_t count, const EqualBeads* equal = nullptr);

class ContactBatch {
 public:
  static constexpr std::size_t kMaxWidth = kContactBlock;

  explicit ContactBatch(KernelIsa isa = default_kernel_isa()) : isa_(isa) {}

  // Room for `contacts`, and the count back at zero; with `equal`, the contacts are added with
  // add_equal.
  void reset(std::size_t contacts, const EqualBeads* equal = nullptr) {
    equal_ = equal ? *equal : EqualBeads{};
    has_equal_ = equal != nullptr;
    const std::size_t blocks = (contacts + kContactBlock - 1) / kContactBlock;
    if (blocks > blocks_.size()) blocks_.resize(blocks);
    base_ = blocks_.empty() ? nullptr : blocks_.front().values;
    count_ = 0;
  }

  // Appends one contact's inputs (the spins and the history are read, not kept by reference).
  void add(const Vec3& separation, const Vec3& velocity, const Vec3& spin_row,
           const Vec3& spin_partner, const Vec3& shear, double radius_row, double radius_partner,
           double mass_row, double mass_partner) {
    double* c = add_equal(separation, velocity, spin_row, spin_partner, shear);
    c[kRadiusRow * kContactBlock] = radius_row;
    c[kRadiusPartner * kContactBlock] = radius_partner;
    c[kMassRow * kContactBlock] = mass_row;
    c[kMassPartner * kContactBlock] = mass_partner;
  }
  // The same for a batch reset with EqualBeads; returns the contact's address.
  double* add_equal(const Vec3& separation, const Vec3& velocity, const Vec3& spin_row,
                    const Vec3& spin_partner, const Vec3& shear) {
    double* c = values() + contact_offset(count_++);
    set(c, kSeparation, separation);
    set(c, kVelocity, velocity);
    set(c, kSpinRow, spin_row);
    set(c, kSpinPartner, spin_partner);
    set(c, kShear, shear);
    return c;
  }

  void evaluate(const ContactParameters& law, double dt) {
    if (count_ > 0) evaluate_contacts(isa_, law, dt, values(), count_, has_equal_ ? &equal_ : nullptr);
  }

  // Read access to the results, by value (a copy of the pointer, so that stores elsewhere cannot
  // make the compiler reload it).
  struct Columns {
    const double* values;
    const double* contact(std::size_t q) const { return values + contact_offset(q); }
    static Vec3 get(const double* c, std::size_t field) {
      return {c[field * kContactBlock], c[(field + 1) * kContactBlock], c[(field + 2) * kContactBlock]};
    }
    Vec3 get(std::size_t field, std::size_t q) const { return get(contact(q), field); }
    double scalar(std::size_t field, std::size_t q) const { return contact(q)[field * kContactBlock]; }
  };
  Columns columns() const { return {base_}; }
  Vec3 get(std::size_t field, std::size_t q) const { return columns().get(field, q); }
  double scalar(std::size_t field, std::size_t q) const { return columns().scalar(field, q); }

 private:
  static void set(double* c, std::size_t field, const Vec3& value) {
    c[field * kContactBlock] = value.x();
    c[(field + 1) * kContactBlock] = value.y();
    c[(field + 2) * kContactBlock] = value.z();
  }

  KernelIsa isa_;
  EqualBeads equal_{};
  bool has_equal_ = false;
  std::size_t count_ = 0;
  // One block of kContactBlock contacts, on cache lines of its own (C++17 aligned new).
  struct alignas(64) Block {
    double values[kContactBlockSize];
  };
  static_assert(sizeof(Block) == kContactBlockSize * sizeof(double));
  double* values() { return base_; }
  std::vector<Block> blocks_;
  double* base_ = nullptr;  // blocks_'s first value, set by reset (so valid after it only)
};

}  // namespace siloscope::dem
