// Cell list plus Verlet half list with a skin; the list owns each pair's tangential history,
// which survives rebuilds and spatial re-sorting.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "siloscope/dem/contact_batch.hpp"
#include "siloscope/dem/particles.hpp"

namespace siloscope::dem {

// Counting-sort cell grid over the particles' bounding box, cells at least `cell_size` wide.
struct CellGrid {
  Vec3 origin = Vec3::Zero();
  double inverse_cell = 1.0;
  int nx = 1, ny = 1, nz = 1;
  std::vector<std::uint32_t> cell_of;     // per particle
  std::vector<std::uint32_t> cell_start;  // size cells + 1
  std::vector<std::uint32_t> members;     // particle indices ordered by cell, stable

  void build(const std::vector<Vec3>& x, double cell_size);
  std::size_t cell_count() const { return static_cast<std::size_t>(nx) * ny * nz; }
};

// The Verlet list and the contact list selected from it, which the force loop walks.
//
// Row i has one slot per Verlet pair (i, j > i), the pairs closer than a_i + a_j + skin at the
// last build: slots [row_start[i], row_start[i + 1]), with the partners in `candidate`, each row
// sorted by j. The contact list holds the Verlet pairs closer than a_i + a_j + contact_skin when it
// was last selected: row i's are contacts [contact_start[i], contact_end[i]), sorted by j, with
// their partner, history and results. A pair outside it cannot touch before it is selected again
// (Simulation selects again once the beads may have closed the gap), so the force loop
// and the gather skip the Verlet pairs open by more than contact_skin (about half of them in a
// settled packing).
//
// The contact list is compact, and each block of kRowsPerBlock rows (the force loop's unit)
// starts at a multiple of kContactBlock: the block's contacts are then lanes [0, count) of the
// force loop's batch and, in the same lanes, of the history (ShearLanes), which the kernel
// updates in place. The gaps between blocks are padding: no row's, their history unused.
struct PairList {
  static constexpr std::size_t kRowsPerBlock = 64;  // rows of a force-loop block
  std::vector<std::uint32_t> row_start;  // size N + 1
  std::vector<std::uint32_t> candidate;  // per slot: the Verlet pair's partner
  std::vector<std::uint32_t> contact_start;  // size N + 1; contact_start[N]: contacts and padding
  std::vector<std::uint32_t> contact_end;    // size N
  std::vector<std::uint32_t> partner;        // per contact
  // Per contact: Delta s_t of i relative to j; zero when not in contact. (The padding's lanes hold
  // whatever the kernel left there, possibly NaN; nothing reads them.)
  ShearLanes shear;
  // The contact list seen from j: for each particle the contacts where it is the partner,
  // ascending (entries [incoming_start[j], incoming_start[j + 1])).
  std::vector<std::uint32_t> incoming_start;
  std::vector<std::uint32_t> incoming_pair;
  // What the last evaluation left for each contact, in contact order (padding included, never
  // written or read): the force F on i (on j: minus it) and the torque on j with its sign changed,
  // (a_j - h)/r (x_i - x_j) x F, h = delta/2 (= (a_j - h) n x F_t). Zero for a pair that was
  // open. In contact order the force loop stores them one after the other, and j's gather reads
  // its entries through incoming_pair: at 20000 beads that ran 24% faster than storing each at
  // its place in j's incoming order (a store to a scattered cache line per contact).
  struct Output {
    Vec3 force = Vec3::Zero();
    Vec3 partner_torque = Vec3::Zero();
  };
  std::vector<Output> output;

  std::size_t pair_count() const { return candidate.size(); }  // Verlet slots
  std::size_t row_count() const { return contact_end.size(); }
  std::size_t contact_list_size() const { return incoming_pair.size(); }  // without padding
  std::size_t output_size() const { return contact_start.empty() ? 0 : contact_start.back(); }  // with padding
};

class NeighborList {
 public:
  // Rebuilds the list for the current positions. When `new_to_old` is non-null the particles were
  // just re-ordered by it (already applied to `particles`), and history is carried across. The
  // contact list is selected with `contact_skin` (infinite: every Verlet pair).
  void rebuild(const Particles& particles, double skin,
               const std::vector<std::uint32_t>* new_to_old,
               double contact_skin = std::numeric_limits<double>::infinity());

  // Selects the contact list again for the current positions: the Verlet pairs closer than
  // a_i + a_j + contact_skin, each keeping its history. A pair left out is open by more than
  // contact_skin, so its history is zero or, if it opened since the last evaluation, deleted.
  void select_contacts(const Particles& particles, double contact_skin);

  // A spatially sorted order (by cell) for cache locality; apply it, then call rebuild with it.
  std::vector<std::uint32_t> spatial_order(const Particles& particles, double skin);

  const PairList& pairs() const { return pairs_; }
  PairList& pairs() { return pairs_; }
  std::size_t rebuild_count() const { return rebuilds_; }
  void set_rebuild_count(std::size_t count) { rebuilds_ = count; }

  // Rebuilds for `particles` with history given per pair (first < second, by index); used on
  // restart, where the list must be built from the positions of the last build. The contact list
  // is then every Verlet pair (select it again for the current positions before using it).
  struct SeedContact {
    std::uint32_t first, second;
    Vec3 shear;
  };
  void rebuild_with_history(const Particles& particles, double skin,
                            std::vector<SeedContact> contacts);

 private:
  void build(const Particles& particles, double skin, const std::vector<SeedContact>& carried,
             double contact_skin);
  // The contact list for the current positions from the Verlet list, with the history of
  // `carried` (sorted by pair; a pair that is not selected loses it). Returns how many carried
  // pairs are not in the Verlet list at all.
  std::size_t select(const Particles& particles, double contact_skin,
                     const std::vector<SeedContact>& carried);
  void build_incoming();
  CellGrid grid_;
  PairList pairs_;
  std::vector<SeedContact> carried_;  // the histories copied out before a selection or rebuild (storage reused)
  std::size_t rebuilds_ = 0;
};

}  // namespace siloscope::dem
