// The force loop's contacts in lanes: the contact list of a block of rows, gathered into blocks
// of 8 contacts, field by field (an array of structures of arrays), evaluated by the contact law
// a SIMD vector at a time, and read back for the scatter. The contacts' history stays in lanes of
// the same layout from step to step (ShearLanes), read and written in place by the kernel. The kernel is compiled for several x86
// instruction sets and chosen at run time; all of them give the same bits (element-wise
// operations, no fused multiply-add).
#pragma once

#include <algorithm>
#include <cstddef>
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
// The outputs of an open pair (|x_i - x_j| >= a_i + a_j) are zero, and so is its history then.
enum ContactField : std::size_t {
  kSeparation = 0,        // in: x_i - x_j
  kVelocity = 3,          // in: v_i - v_j
  kSpinRow = 6,           // in: w_i
  kSpinPartner = 9,       // in: w_j
  kRadiusRow = 12,        // in: a_i
  kRadiusPartner = 13,    // in: a_j
  kMassRow = 14,          // in: m_i
  kMassPartner = 15,      // in: m_j
  kForce = 16,            // out: force on i
  kTorquePartner = 19,    // out: (a_j - h)/r (x_i - x_j) x F, h = delta/2; the torque on j is minus it
  kTorqueArmRow = 22,     // out: (a_i - h) n x F_t; the torque on i is minus it
  kContactFieldCount = 25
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

// Contact histories (Delta s_t of i relative to j) in the same blocks of kContactBlock lanes,
// component by component: contact c's at block c / kContactBlock, lane c % kContactBlock. A
// contact list keeps them so from step to step, and the kernel reads and writes them in place
// (a history is not copied into the batch and back at every step).
inline constexpr std::size_t kShearBlockSize = 3 * kContactBlock;  // doubles

// `values` resized to `size`, the entries it keeps left as they are (the caller overwrites them
// all). One that must grow gets a new array with the old one freed first (growing in place would
// hold both at once: a run's memory peak is set where the contact list is selected), and 1/8
// more room, so that a list that grows a little at each selection is not allocated (and its
// pages faulted in) again each time.
template <class Vector>
void resize_to_overwrite(Vector& values, std::size_t size) {
  if (size > values.capacity()) {
    Vector().swap(values);
    values.reserve(size + size / 8);
  }
  values.resize(size);
}

// `values` holding `size` copies of `value` (its storage grown as resize_to_overwrite does).
template <class Vector, class Value>
void reassign(Vector& values, std::size_t size, const Value& value) {
  resize_to_overwrite(values, size);
  std::fill(values.begin(), values.end(), value);
}

constexpr std::size_t shear_offset(std::size_t c) {
  return c / kContactBlock * kShearBlockSize + c % kContactBlock;
}
class ShearLanes {
 public:
  // Room for `contacts` (rounded up to whole blocks), all zero (reassign).
  void assign(std::size_t contacts) { reassign(blocks_, block_count(contacts), Block{}); }
  // Room for `contacts` (rounded up to whole blocks), the lanes left as they are: the caller
  // writes every one of them.
  void resize_to_overwrite(std::size_t contacts) {
    dem::resize_to_overwrite(blocks_, block_count(contacts));
  }
  Vec3 get(std::size_t c) const {
    const double* s = lanes() + shear_offset(c);
    return {s[0], s[kContactBlock], s[2 * kContactBlock]};
  }
  void set(std::size_t c, const Vec3& shear) {
    double* s = lanes() + shear_offset(c);
    s[0] = shear.x();
    s[kContactBlock] = shear.y();
    s[2 * kContactBlock] = shear.z();
  }
  // The lanes from contact c on, c a multiple of kContactBlock (what evaluate_contacts takes).
  double* block_at(std::size_t c) { return lanes() + shear_offset(c); }
  const double* lanes() const { return blocks_.empty() ? nullptr : blocks_.front().values; }
  double* lanes() { return blocks_.empty() ? nullptr : blocks_.front().values; }

 private:
  struct alignas(64) Block {
    double values[kShearBlockSize] = {};
  };
  static std::size_t block_count(std::size_t contacts) {
    return (contacts + kContactBlock - 1) / kContactBlock;
  }
  std::vector<Block> blocks_;
};

// Evaluates contacts [0, count) of `values` (laid out as above), with their histories in `shear`
// (ShearLanes::block_at), which it updates. The last block's spare lanes hold whatever earlier
// contacts left (the storage is initialised once), and their results, possibly NaN, are never
// read; the history's spare lanes of that block are overwritten too (a contact list pads each
// block of rows to whole blocks of lanes for it). With `equal` non-null, kRadius* and kMass* are
// not read.
void evaluate_contacts(KernelIsa isa, const ContactParameters& law, double dt, double* values,
                       double* shear, std::size_t count, const EqualBeads* equal = nullptr);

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

  // Appends one contact's inputs (the spins are read, not kept by reference).
  void add(const Vec3& separation, const Vec3& velocity, const Vec3& spin_row,
           const Vec3& spin_partner, double radius_row, double radius_partner, double mass_row,
           double mass_partner) {
    double* c = add_equal(separation, velocity, spin_row, spin_partner);
    c[kRadiusRow * kContactBlock] = radius_row;
    c[kRadiusPartner * kContactBlock] = radius_partner;
    c[kMassRow * kContactBlock] = mass_row;
    c[kMassPartner * kContactBlock] = mass_partner;
  }
  // The same for a batch reset with EqualBeads; returns the contact's address.
  double* add_equal(const Vec3& separation, const Vec3& velocity, const Vec3& spin_row,
                    const Vec3& spin_partner) {
    double* c = values() + contact_offset(count_++);
    set(c, kSeparation, separation);
    set(c, kVelocity, velocity);
    set(c, kSpinRow, spin_row);
    set(c, kSpinPartner, spin_partner);
    return c;
  }

  // The contacts' histories are `shear` (ShearLanes::block_at of the first contact's), in order.
  void evaluate(const ContactParameters& law, double dt, double* shear) {
    if (count_ > 0) evaluate_contacts(isa_, law, dt, values(), shear, count_, has_equal_ ? &equal_ : nullptr);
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
