// Cell grid, half Verlet list and the transfer of contact history across rebuilds.
#include "siloscope/dem/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace siloscope::dem {

void CellGrid::build(const std::vector<Vec3>& x, double cell_size) {
  const std::size_t n = x.size();
  Vec3 lo = Vec3::Constant(0.0), hi = Vec3::Constant(0.0);
  if (n > 0) {
    lo = hi = x[0];
    for (const Vec3& p : x) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  origin = lo;
  inverse_cell = 1.0 / cell_size;
  const Vec3 span = hi - lo;
  // Cap the grid so a stray particle far away cannot blow up memory: beyond the cap cells grow.
  constexpr double kMaxCells = 1 << 24;
  double size = cell_size;
  auto dims = [&](double s) {
    return std::array<int, 3>{1 + static_cast<int>(span.x() / s), 1 + static_cast<int>(span.y() / s),
                              1 + static_cast<int>(span.z() / s)};
  };
  auto d = dims(size);
  while (static_cast<double>(d[0]) * d[1] * d[2] > kMaxCells) {
    size *= 1.5;
    d = dims(size);
  }
  inverse_cell = 1.0 / size;
  nx = d[0];
  ny = d[1];
  nz = d[2];

  cell_of.resize(n);
  cell_start.assign(cell_count() + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 r = (x[i] - origin) * inverse_cell;
    const int cx = std::min(nx - 1, static_cast<int>(r.x()));
    const int cy = std::min(ny - 1, static_cast<int>(r.y()));
    const int cz = std::min(nz - 1, static_cast<int>(r.z()));
    cell_of[i] = static_cast<std::uint32_t>((static_cast<std::size_t>(cz) * ny + cy) * nx + cx);
    ++cell_start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < cell_count(); ++c) cell_start[c + 1] += cell_start[c];
  members.resize(n);
  std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) members[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
}

std::vector<std::uint32_t> NeighborList::spatial_order(const Particles& particles, double skin) {
  double max_radius = 0.0;
  for (double r : particles.radius) max_radius = std::max(max_radius, r);
  grid_.build(particles.position, 2.0 * max_radius + skin);
  return grid_.members;
}

namespace {

using CarriedContact = NeighborList::SeedContact;

// Into `out` (its storage reused: a run selects the contact list every ~50 steps), in row order.
// Rows go in chunks over the threads, each chunk's contacts counted first and then written at
// its own offset, so `out` is the same for any team (at 2e6 beads a serial copy took about a
// sixth of a selection's time).
void active_contacts(const PairList& pairs, const std::vector<std::uint32_t>* new_to_old,
                     std::size_t n, std::vector<CarriedContact>& out) {
  std::vector<std::uint32_t> old_to_new;
  if (new_to_old) {
    old_to_new.resize(n);
    for (std::size_t k = 0; k < n; ++k) old_to_new[(*new_to_old)[k]] = static_cast<std::uint32_t>(k);
  }
  // Rows exist for the particles present at the last build; ones added since have no history.
  const std::size_t rows = pairs.row_count();
  constexpr std::size_t kChunk = 64;  // (small enough that the tests' few hundred beads span several)
  const std::size_t chunks = (rows + kChunk - 1) / kChunk;
  const auto has_history = [&](std::uint32_t k) {
    return pairs.shear.get(k) != Vec3::Zero();  // (not squaredNorm: a history below 1e-162 is one too)
  };
  std::vector<std::size_t> chunk_start(chunks + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < chunks; ++c) {
    std::size_t count = 0;
    for (std::size_t i = c * kChunk; i < std::min(rows, (c + 1) * kChunk); ++i)
      for (std::uint32_t k = pairs.contact_start[i]; k < pairs.contact_end[i]; ++k) count += has_history(k);
    chunk_start[c + 1] = count;
  }
  for (std::size_t c = 0; c < chunks; ++c) chunk_start[c + 1] += chunk_start[c];
  out.resize(chunk_start[chunks]);  // (no clear first: only the entries beyond the old size are initialised)
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < chunks; ++c) {
    std::size_t at = chunk_start[c];
    for (std::size_t i = c * kChunk; i < std::min(rows, (c + 1) * kChunk); ++i) {
      for (std::uint32_t k = pairs.contact_start[i]; k < pairs.contact_end[i]; ++k) {
        if (!has_history(k)) continue;
        Vec3 s = pairs.shear.get(k);
        std::uint32_t a = static_cast<std::uint32_t>(i), b = pairs.partner[k];
        if (new_to_old) {
          a = old_to_new[a];
          b = old_to_new[b];
          if (a > b) {
            std::swap(a, b);
            s = -s;  // the displacement of j relative to i is minus that of i relative to j
          }
        }
        out[at++] = {a, b, s};
      }
    }
  }
  if (new_to_old) {
    std::sort(out.begin(), out.end(), [](const CarriedContact& l, const CarriedContact& r) {
      return std::tie(l.first, l.second) < std::tie(r.first, r.second);
    });
  }
}

}  // namespace

void NeighborList::rebuild(const Particles& particles, double skin,
                           const std::vector<std::uint32_t>* new_to_old, double contact_skin) {
  std::vector<CarriedContact> carried;
  active_contacts(pairs_, new_to_old, particles.size(), carried);
  pairs_ = PairList{};  // the old list is not needed any more: peak memory is one list, not two
  build(particles, skin, carried, contact_skin);
}

void NeighborList::rebuild_with_history(const Particles& particles, double skin,
                                        std::vector<SeedContact> contacts) {
  for (SeedContact& c : contacts) {
    if (c.first > c.second) std::swap(c.first, c.second), c.shear = -c.shear;
  }
  std::sort(contacts.begin(), contacts.end(), [](const SeedContact& l, const SeedContact& r) {
    return std::tie(l.first, l.second) < std::tie(r.first, r.second);
  });
  for (std::size_t c = 1; c < contacts.size(); ++c) {
    if (contacts[c].first == contacts[c - 1].first && contacts[c].second == contacts[c - 1].second)
      throw std::runtime_error("contact history: the pair (" + std::to_string(contacts[c].first) + ", " +
                               std::to_string(contacts[c].second) +
                               ") is given twice; the restart state is damaged");
  }
  build(particles, skin, contacts, std::numeric_limits<double>::infinity());
}

void NeighborList::build(const Particles& particles, double skin,
                         const std::vector<SeedContact>& carried, double contact_skin) {
  const std::size_t n = particles.size();
  if (n >= (std::size_t{1} << 31)) throw std::length_error("too many particles for 32-bit indices");

  double max_radius = 0.0;
  for (double r : particles.radius) max_radius = std::max(max_radius, r);
  grid_.build(particles.position, 2.0 * max_radius + skin);

  const auto& x = particles.position;
  const auto& a = particles.radius;
  PairList next;
  next.row_start.assign(n + 1, 0);

  // Two passes (count, fill) so each row is written by one thread: deterministic for any team.
  auto visit = [&](std::size_t i, auto&& emit) {
    const std::uint32_t c = grid_.cell_of[i];
    const int cx = static_cast<int>(c % grid_.nx);
    const int cy = static_cast<int>((c / grid_.nx) % grid_.ny);
    const int cz = static_cast<int>(c / (static_cast<std::size_t>(grid_.nx) * grid_.ny));
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = cz + dz;
      if (z < 0 || z >= grid_.nz) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = cy + dy;
        if (y < 0 || y >= grid_.ny) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = cx + dx;
          if (xx < 0 || xx >= grid_.nx) continue;
          const std::size_t cell = (static_cast<std::size_t>(z) * grid_.ny + y) * grid_.nx + xx;
          for (std::uint32_t m = grid_.cell_start[cell]; m < grid_.cell_start[cell + 1]; ++m) {
            const std::uint32_t j = grid_.members[m];
            if (j <= i) continue;
            const double cut = a[i] + a[j] + skin;
            if ((x[i] - x[j]).squaredNorm() < cut * cut) emit(j);
          }
        }
      }
    }
  };

  // One visit of the cells per bead: each chunk of rows collects its rows' partners (each row
  // sorted by j) in its own buffer; then the rows are laid out and the buffers copied into place.
  // Each row is written by one thread, so the list is the same for any team (and the same as
  // counting first and filling after, which visited every bead's cells twice).
  constexpr std::size_t kChunk = 1024;
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  std::vector<std::vector<std::uint32_t>> found(chunks);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    std::vector<std::uint32_t>& partners = found[c];
    const std::size_t first = c * kChunk, last = std::min(n, first + kChunk);
    partners.reserve(8 * (last - first));  // a dense packing's half list has about 7 per bead
    for (std::size_t i = first; i < last; ++i) {
      const std::size_t row_first = partners.size();
      visit(i, [&](std::uint32_t j) { partners.push_back(j); });
      std::sort(partners.begin() + static_cast<std::ptrdiff_t>(row_first), partners.end());
      next.row_start[i + 1] = static_cast<std::uint32_t>(partners.size() - row_first);
    }
  }
  for (std::size_t i = 0; i < n; ++i) next.row_start[i + 1] += next.row_start[i];
  next.candidate.resize(next.row_start[n]);
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < chunks; ++c) {
    std::copy(found[c].begin(), found[c].end(), next.candidate.begin() + next.row_start[c * kChunk]);
    std::vector<std::uint32_t>().swap(found[c]);
  }
  pairs_ = std::move(next);
  ++rebuilds_;
  const std::size_t lost = select(particles, contact_skin, carried);
  if (lost > 0) {
    // Cannot happen for a touching pair: it is within the cut-off.
    throw std::logic_error("neighbour rebuild lost " + std::to_string(lost) +
                           " contacts with history; the skin criterion was violated");
  }
}

void NeighborList::select_contacts(const Particles& particles, double contact_skin) {
  if (pairs_.row_start.size() != particles.size() + 1 || particles.size() != pairs_.row_count())
    throw std::logic_error("select_contacts: no list built for these particles");
  // The pairs with history, copied out before the list is rewritten (in pair order, so sorted).
  active_contacts(pairs_, nullptr, particles.size(), carried_);
  select(particles, contact_skin, carried_);
}

std::size_t NeighborList::select(const Particles& particles, double contact_skin,
                                 const std::vector<SeedContact>& carried) {
  PairList& pl = pairs_;
  const std::size_t n = pl.row_start.size() - 1;
  const auto& x = particles.position;
  const auto& a = particles.radius;
  std::vector<std::uint32_t> carried_start(n + 1, 0);
  for (const CarriedContact& c : carried) ++carried_start[c.first + 1];
  for (std::size_t i = 0; i < n; ++i) carried_start[i + 1] += carried_start[i];
  const auto selected = [&](const Vec3& x_i, double a_i, std::uint32_t j) {
    const double cut = a_i + a[j] + contact_skin;
    return (x_i - x[j]).squaredNorm() < cut * cut;
  };
  // Count, then lay out (each block of rows from a whole block of lanes on), then fill: each row
  // is written by one thread, and the list is the same for any team.
  pl.contact_end.assign(n, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t count = 0;
    for (std::uint32_t k = pl.row_start[i]; k < pl.row_start[i + 1]; ++k)
      count += selected(x[i], a[i], pl.candidate[k]) ? 1 : 0;
    pl.contact_end[i] = count;
  }
  const auto whole_blocks = [](std::size_t c) { return (c + kContactBlock - 1) / kContactBlock * kContactBlock; };
  pl.contact_start.assign(n + 1, 0);
  std::size_t total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i % PairList::kRowsPerBlock == 0) total = whole_blocks(total);
    if (total + pl.contact_end[i] >= (std::size_t{1} << 32)) throw std::length_error("too many contacts for 32-bit indices");
    pl.contact_start[i] = static_cast<std::uint32_t>(total);
    total += pl.contact_end[i];
    pl.contact_end[i] = static_cast<std::uint32_t>(total);
  }
  total = whole_blocks(total);
  pl.contact_start[n] = static_cast<std::uint32_t>(total);
  reassign(pl.partner, total, 0u);
  pl.shear.assign(total);
  std::size_t lost = 0;
#pragma omp parallel for schedule(static) reduction(+ : lost)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 x_i = x[i];
    const double a_i = a[i];
    std::uint32_t c = pl.contact_start[i];
    std::uint32_t h = carried_start[i];  // merged with the row (both sorted by partner)
    for (std::uint32_t k = pl.row_start[i]; k < pl.row_start[i + 1]; ++k) {
      const std::uint32_t j = pl.candidate[k];
      for (; h < carried_start[i + 1] && carried[h].second < j; ++h) ++lost;
      const bool has_history = h < carried_start[i + 1] && carried[h].second == j;
      if (selected(x_i, a_i, j)) {
        pl.partner[c] = j;
        if (has_history) pl.shear.set(c, carried[h].shear);
        ++c;
      }
      h += has_history ? 1 : 0;
    }
    lost += carried_start[i + 1] - h;
  }
  build_incoming();
  return lost;
}

// The incoming view, filled in pair order so it is the same for every thread count; each
// particle's entries ascend (compute_forces relies on the first being the earliest row's).
void NeighborList::build_incoming() {
  PairList& pl = pairs_;
  const std::size_t n = pl.row_count();
  pl.incoming_start.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = pl.contact_start[i]; k < pl.contact_end[i]; ++k) ++pl.incoming_start[pl.partner[k] + 1];
  for (std::size_t i = 0; i < n; ++i) pl.incoming_start[i + 1] += pl.incoming_start[i];
  const std::size_t total = pl.incoming_start[n];
  reassign(pl.incoming_pair, total, 0u);
  // The results start at zero (an open pair's); the next evaluation writes them all.
  reassign(pl.output, pl.output_size(), PairList::Output{});
  std::vector<std::uint32_t> fill(pl.incoming_start.begin(), pl.incoming_start.end() - 1);
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t k = pl.contact_start[i]; k < pl.contact_end[i]; ++k) {
      pl.incoming_pair[fill[pl.partner[k]]++] = k;
    }
  }
}

}  // namespace siloscope::dem
