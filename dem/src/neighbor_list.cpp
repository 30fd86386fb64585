// Cell grid, half Verlet list and the transfer of contact history across rebuilds.
#include "siloscope/dem/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <parallel/algorithm>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "siloscope/dem/ordered_compaction.hpp"

namespace siloscope::dem {

void CellGrid::build(const std::vector<Vec3>& x, double cell_size) {
  const std::size_t n = x.size();
  Vec3 lo = Vec3::Constant(0.0), hi = Vec3::Constant(0.0);
  if (n > 0) {
    double lo_x = x[0].x(), lo_y = x[0].y(), lo_z = x[0].z();
    double hi_x = lo_x, hi_y = lo_y, hi_z = lo_z;
#pragma omp parallel for schedule(static) reduction(min                 \
                                                    : lo_x, lo_y, lo_z) \
    reduction(max                                                       \
              : hi_x, hi_y, hi_z)
    for (std::size_t i = 0; i < n; ++i) {
      lo_x = std::min(lo_x, x[i].x());
      lo_y = std::min(lo_y, x[i].y());
      lo_z = std::min(lo_z, x[i].z());
      hi_x = std::max(hi_x, x[i].x());
      hi_y = std::max(hi_y, x[i].y());
      hi_z = std::max(hi_z, x[i].z());
    }
    lo = Vec3(lo_x, lo_y, lo_z);
    hi = Vec3(hi_x, hi_y, hi_z);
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
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 r = (x[i] - origin) * inverse_cell;
    const int cx = std::min(nx - 1, static_cast<int>(r.x()));
    const int cy = std::min(ny - 1, static_cast<int>(r.y()));
    const int cz = std::min(nz - 1, static_cast<int>(r.z()));
    cell_of[i] = static_cast<std::uint32_t>((static_cast<std::size_t>(cz) * ny + cy) * nx + cx);
  }
  // (The counting sort stays serial: it keeps each cell's members in index order.)
  cell_start.assign(cell_count() + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start[cell_of[i] + 1];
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
// Rows go in chunks over the threads (ordered_compaction), so `out` is the same for any team (at
// 2e6 beads a serial copy took about a sixth of a selection's time).
void active_contacts(const PairList& pairs, const std::vector<std::uint32_t>* new_to_old,
                     std::size_t n, std::vector<CarriedContact>& out) {
  std::vector<std::uint32_t> old_to_new;
  if (new_to_old) {
    old_to_new.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n; ++k) old_to_new[(*new_to_old)[k]] = static_cast<std::uint32_t>(k);
  }
  const auto has_history = [&](std::uint32_t k) {
    return pairs.shear.get(k) != Vec3::Zero();  // (not squaredNorm: a history below 1e-162 is one too)
  };
  // Rows exist for the particles present at the last build; ones added since have no history.
  // (Chunks of 64 rows: small enough that the tests' few hundred beads span several.)
  ordered_compaction(
      pairs.row_count(), 64,
      [&](std::size_t i) {
        std::size_t count = 0;
        for (std::uint32_t k = pairs.contact_start[i]; k < pairs.contact_end[i]; ++k)
          count += has_history(k);
        return count;
      },
      // (Every entry is written below. A plain resize would grow the storage to twice its size,
      // and this copy, kept for the next selection, is one of a run's largest arrays.)
      [&](std::size_t total) { resize_to_overwrite(out, total); },
      [&](std::size_t i, std::size_t at) {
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
        return at;
      });
  if (new_to_old) {
    // The pairs are distinct, so any sort gives this order: the threads share it.
    __gnu_parallel::sort(out.begin(), out.end(),
                         [](const CarriedContact& l, const CarriedContact& r) {
                           return std::tie(l.first, l.second) < std::tie(r.first, r.second);
                         });
  }
}

// This thread's share [first, last) of `count` items, the shares in thread order (called inside
// a parallel region).
std::pair<std::size_t, std::size_t> own_share(std::size_t count) {
  const auto thread = static_cast<std::size_t>(omp_get_thread_num());
  const auto team = static_cast<std::size_t>(omp_get_num_threads());
  return {count * thread / team, count * (thread + 1) / team};
}

}  // namespace

void NeighborList::rebuild(const Particles& particles, double skin,
                           const std::vector<std::uint32_t>* new_to_old, double contact_skin) {
  // (Into select_contacts' storage: a rebuild's copy is as large as a selection's.)
  active_contacts(pairs_, new_to_old, particles.size(), carried_);
  pairs_ = PairList{};  // the old list is not needed any more: peak memory is one list, not two
  build(particles, skin, carried_, contact_skin);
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
  // The results of a restored list start at zero (an open pair's) until the next evaluation.
  reassign(pairs_.output, pairs_.output_size(), PairList::Output{});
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
  std::vector<std::uint32_t> row_start(n + 1, 0), candidate;  // the Verlet list (PairList)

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
      row_start[i + 1] = static_cast<std::uint32_t>(partners.size() - row_first);
    }
  }
  for (std::size_t i = 0; i < n; ++i) row_start[i + 1] += row_start[i];
  candidate.resize(row_start[n]);
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < chunks; ++c) {
    std::copy(found[c].begin(), found[c].end(), candidate.begin() + row_start[c * kChunk]);
    std::vector<std::uint32_t>().swap(found[c]);
  }
  pairs_.row_start = std::move(row_start);
  pairs_.candidate = std::move(candidate);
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
  // Row i's carried pairs: [carried_start[i], carried_start[i + 1]) (`carried` is sorted by pair).
  std::vector<std::uint32_t> carried_start(n + 1);
#pragma omp parallel
  {
    const auto [first, last] = own_share(n);
    auto h = static_cast<std::size_t>(
        std::partition_point(carried.begin(), carried.end(),
                             [&](const CarriedContact& c) { return c.first < first; }) -
        carried.begin());
    for (std::size_t i = first; i < last; ++i) {
      carried_start[i] = static_cast<std::uint32_t>(h);
      while (h < carried.size() && carried[h].first == i) ++h;
    }
  }
  carried_start[n] = static_cast<std::uint32_t>(carried.size());
  const auto selected = [&](const Vec3& x_i, double a_i, std::uint32_t j) {
    const double cut = a_i + a[j] + contact_skin;
    return (x_i - x[j]).squaredNorm() < cut * cut;
  };
  // Count, then lay out (each block of rows from a whole block of lanes on), then fill: each row
  // is written by one thread, and the list is the same for any team.
  pl.contact_end.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t count = 0;
    for (std::uint32_t k = pl.row_start[i]; k < pl.row_start[i + 1]; ++k)
      count += selected(x[i], a[i], pl.candidate[k]) ? 1 : 0;
    pl.contact_end[i] = count;
  }
  const auto whole_blocks = [](std::size_t c) { return (c + kContactBlock - 1) / kContactBlock * kContactBlock; };
  pl.contact_start.resize(n + 1);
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
  // Every entry is written below, the padding too (by the row before it), so neither array is
  // cleared first.
  resize_to_overwrite(pl.partner, total);
  pl.shear.resize_to_overwrite(total);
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
        pl.shear.set(c, has_history ? carried[h].shear : Vec3::Zero());
        ++c;
      }
      h += has_history ? 1 : 0;
    }
    lost += carried_start[i + 1] - h;
    // The padding up to the next row's block: no pair's, zero.
    for (; c < pl.contact_start[i + 1]; ++c) {
      pl.partner[c] = 0;
      pl.shear.set(c, Vec3::Zero());
    }
  }
  build_incoming();
  return lost;
}

// The incoming view: partner j's entries are the contacts of rows i < j with partner j, in pair
// order (compute_forces relies on the first being the earliest row's). Each thread owns a range
// of partners and walks, in pair order, only the rows that can hold one of them: from the first
// row block whose largest partner reaches the range (in a spatially sorted packing, a few cell
// layers before it) up to the range's end. So every entry list is written by one thread in the
// serial transpose's order: the view is the same for any team.
void NeighborList::build_incoming() {
  PairList& pl = pairs_;
  const std::size_t n = pl.row_count();
  constexpr std::size_t kBlock = PairList::kRowsPerBlock;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::uint32_t> reach(blocks);  // the largest partner of the rows up to block b's end
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b) {
    std::uint32_t largest = 0;
    for (std::size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i)
      if (pl.contact_end[i] > pl.contact_start[i])
        largest = std::max(largest, pl.partner[pl.contact_end[i] - 1]);
    reach[b] = largest;
  }
  for (std::size_t b = 1; b < blocks; ++b) reach[b] = std::max(reach[b], reach[b - 1]);
  pl.incoming_start.resize(n + 1);
  pl.incoming_start[0] = 0;
  std::vector<std::size_t> share_total;
#pragma omp parallel
  {
    const auto [first, last] = own_share(n);
    const std::size_t rows_from =
        kBlock * static_cast<std::size_t>(std::lower_bound(reach.begin(), reach.end(), first) -
                                          reach.begin());
    // Calls visit(j, k) for the contacts with a partner in [first, last), in pair order.
    const auto walk = [&](auto&& visit) {
      for (std::size_t i = rows_from; i < last; ++i)
        for (std::uint32_t k = pl.contact_start[i]; k < pl.contact_end[i]; ++k) {
          const std::uint32_t j = pl.partner[k];
          if (j >= first && j < last) visit(j, k);
        }
    };
    // Counts, then the starts: this range's running sum after the ranges before it.
    std::vector<std::uint32_t> cursor(last - first, 0);
    walk([&](std::uint32_t j, std::uint32_t) { ++cursor[j - first]; });
#pragma omp single
    share_total.assign(static_cast<std::size_t>(omp_get_num_threads()) + 1, 0);
    const auto thread = static_cast<std::size_t>(omp_get_thread_num());
    std::size_t own = 0;
    for (std::uint32_t count : cursor) own += count;
    share_total[thread + 1] = own;
#pragma omp barrier
    std::size_t at = 0;
    for (std::size_t t = 0; t <= thread; ++t) at += share_total[t];
    for (std::size_t j = first; j < last; ++j) {
      const std::uint32_t count = cursor[j - first];
      cursor[j - first] = static_cast<std::uint32_t>(at);
      at += count;
      pl.incoming_start[j + 1] = static_cast<std::uint32_t>(at);
    }
#pragma omp single
    {
      std::size_t total = 0;
      for (std::size_t t : share_total) total += t;
      resize_to_overwrite(pl.incoming_pair, total);  // every entry is written below
    }
    walk([&](std::uint32_t j, std::uint32_t k) { pl.incoming_pair[cursor[j - first]++] = k; });
  }
}

}  // namespace siloscope::dem
