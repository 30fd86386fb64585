// The force loop's contacts in lanes: the touching pairs of a block of rows, gathered into one
// array per field (structure of arrays), evaluated by the contact law a SIMD vector at a time, and
// read back for the scatter. The kernel is compiled for several x86 instruction sets and chosen at
// run time; all of them give the same bits (element-wise operations, no fused multiply-add).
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
  kPartnerLever = 22,     // out: (a_j - h)/r (h = delta/2): the torque on j is minus it times (x_i - x_j) x F
  kTorqueArmRow = 23,     // out: (a_i - h) n x F_t; the torque on i is minus it
  kContactFieldCount = 26
};

// Beads all of one radius and mass (the paper's monodisperse packings): a batch then carries no
// radii or masses (their four fields are not written) and the kernel takes these, with the same
// bits as when every contact carries them.
struct EqualBeads {
  double radius, mass;
};

// Evaluates contacts [0, count) of `values` (field f of contact q at values[f * stride + q]).
// stride leaves room for a whole last vector: its spare lanes hold whatever earlier contacts left
// (the storage is initialised once), and their results, possibly NaN, are never read.
// With `equal` non-null, kRadius* and kMass* are not read.
void evaluate_contacts(KernelIsa isa, const ContactParameters& law, double dt, double* values,
                       std::size_t stride, std::size_t count, const EqualBeads* equal = nullptr);

class ContactBatch {
 public:
  static constexpr std::size_t kMaxWidth = 8;  // doubles in the widest vector (AVX-512)

  explicit ContactBatch(KernelIsa isa = default_kernel_isa()) : isa_(isa) {}

  // Room for `contacts`, cleared; with `equal`, the contacts are added with add_equal.
  void reset(std::size_t contacts, const EqualBeads* equal = nullptr) {
    equal_ = equal ? *equal : EqualBeads{};
    has_equal_ = equal != nullptr;
    const std::size_t capacity = (contacts + kMaxWidth - 1) / kMaxWidth * kMaxWidth + kMaxWidth;
    if (capacity > stride_) {
      stride_ = capacity;
      values_.resize(stride_ * kContactFieldCount);
    }
    count_ = 0;
  }

  // Appends one contact's inputs (the spins and the history are read, not kept by reference).
  void add(const Vec3& separation, const Vec3& velocity, const Vec3& spin_row,
           const Vec3& spin_partner, const Vec3& shear, double radius_row, double radius_partner,
           double mass_row, double mass_partner) {
    const std::size_t q = count_++;
    set(kSeparation, q, separation);
    set(kVelocity, q, velocity);
    set(kSpinRow, q, spin_row);
    set(kSpinPartner, q, spin_partner);
    set(kShear, q, shear);
    values_[kRadiusRow * stride_ + q] = radius_row;
    values_[kRadiusPartner * stride_ + q] = radius_partner;
    values_[kMassRow * stride_ + q] = mass_row;
    values_[kMassPartner * stride_ + q] = mass_partner;
  }
  // The same for a batch reset with EqualBeads.
  void add_equal(const Vec3& separation, const Vec3& velocity, const Vec3& spin_row,
                 const Vec3& spin_partner, const Vec3& shear) {
    const std::size_t q = count_++;
    set(kSeparation, q, separation);
    set(kVelocity, q, velocity);
    set(kSpinRow, q, spin_row);
    set(kSpinPartner, q, spin_partner);
    set(kShear, q, shear);
  }

  void evaluate(const ContactParameters& law, double dt) {
    if (count_ > 0) evaluate_contacts(isa_, law, dt, values_.data(), stride_, count_, has_equal_ ? &equal_ : nullptr);
  }

  // Read access to the results, by value (a copy of the pointer and stride, so that stores
  // elsewhere cannot make the compiler reload them).
  struct Columns {
    const double* values;
    std::size_t stride;
    Vec3 get(std::size_t field, std::size_t q) const {
      const double* v = values + field * stride + q;
      return {v[0], v[stride], v[2 * stride]};
    }
    double scalar(std::size_t field, std::size_t q) const { return values[field * stride + q]; }
  };
  Columns columns() const { return {values_.data(), stride_}; }
  Vec3 get(std::size_t field, std::size_t q) const { return columns().get(field, q); }
  double scalar(std::size_t field, std::size_t q) const { return columns().scalar(field, q); }

 private:
  void set(std::size_t field, std::size_t q, const Vec3& value) {
    double* v = values_.data() + field * stride_ + q;
    v[0] = value.x();
    v[stride_] = value.y();
    v[2 * stride_] = value.z();
  }

  KernelIsa isa_;
  EqualBeads equal_{};
  bool has_equal_ = false;
  std::size_t stride_ = 0;
  std::size_t count_ = 0;
  std::vector<double> values_;
};

}  // namespace siloscope::dem
