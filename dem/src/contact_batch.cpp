// Choosing the lane kernel's instruction set (contact_batch.hpp).
#include "siloscope/dem/contact_batch.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace siloscope::dem {

namespace detail {
void evaluate_contacts_baseline(const ContactParameters&, double, double*, double*, std::size_t, const EqualBeads*);
#ifdef SILOSCOPE_X86_KERNELS
void evaluate_contacts_avx2(const ContactParameters&, double, double*, double*, std::size_t, const EqualBeads*);
void evaluate_contacts_avx512(const ContactParameters&, double, double*, double*, std::size_t, const EqualBeads*);
#endif
}  // namespace detail

std::string_view kernel_isa_name(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::kAvx2: return "avx2";
    case KernelIsa::kAvx512: return "avx512";
    case KernelIsa::kBaseline:
    default: return "baseline";
  }
}

bool kernel_isa_available(KernelIsa isa) {
#ifdef SILOSCOPE_X86_KERNELS
  __builtin_cpu_init();
  switch (isa) {
    case KernelIsa::kAvx2: return __builtin_cpu_supports("x86-64-v3");
    case KernelIsa::kAvx512: return __builtin_cpu_supports("x86-64-v4");
    case KernelIsa::kBaseline:
    default: return true;
  }
#else
  return isa == KernelIsa::kBaseline;
#endif
}

KernelIsa kernel_isa_from_name(std::string_view name) {
  for (KernelIsa isa : {KernelIsa::kBaseline, KernelIsa::kAvx2, KernelIsa::kAvx512}) {
    if (kernel_isa_name(isa) != name) continue;
    if (!kernel_isa_available(isa))
      throw std::runtime_error("SILOSCOPE_KERNEL=" + std::string(name) +
                               ": this CPU or build lacks it; unset it or choose baseline");
    return isa;
  }
  throw std::runtime_error("SILOSCOPE_KERNEL=" + std::string(name) +
                           ": unknown; choose baseline, avx2 or avx512");
}

KernelIsa default_kernel_isa() {
  static const KernelIsa chosen = [] {
    if (const char* name = std::getenv("SILOSCOPE_KERNEL")) return kernel_isa_from_name(name);
    for (KernelIsa isa : {KernelIsa::kAvx512, KernelIsa::kAvx2})
      if (kernel_isa_available(isa)) return isa;
    return KernelIsa::kBaseline;
  }();
  return chosen;
}

void evaluate_contacts(KernelIsa isa, const ContactParameters& law, double dt, double* values,
                       double* shear, std::size_t count, const EqualBeads* equal) {
  switch (isa) {
#ifdef SILOSCOPE_X86_KERNELS
    case KernelIsa::kAvx512: return detail::evaluate_contacts_avx512(law, dt, values, shear, count, equal);
    case KernelIsa::kAvx2: return detail::evaluate_contacts_avx2(law, dt, values, shear, count, equal);
#endif
    default: return detail::evaluate_contacts_baseline(law, dt, values, shear, count, equal);
  }
}

}  // namespace siloscope::dem
