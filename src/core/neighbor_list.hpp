// Cell list + Verlet neighbor lists in CSR form, with a skin: rebuilt when a grain has
// moved more than half the skin since the last build. Two lists come out of one cell
// pass: the contact list (cut-off D_l + skin) and the wider probe list the packing
// fraction needs (MODEL.md §4: probe radius R_i + D_l, so a grain j matters up to
// R_i + D_l + R_j ≤ 2 D_l, more with lift probes).
//
// The lists are half lists (each pair once, so each pair's geometry is computed once),
// and each carries a slot index: a pass over grain i's pairs adds their effect on i in
// a register and writes their effect on each partner j to a slot of j's (no two pairs
// share a slot, so threads never collide); each grain then adds its slots in slot order.
// Every sum thus has one fixed order, whatever the number of threads. (A one-thread pass
// over the pairs in list order may add each partner's effect to it directly: it arrives
// in slot order, the same sum; see PartnerSums in core/engine.hpp.)
//
// Periodic images are explicit: a pair is (i, j, image) with r_ij = x_i − (x_j + shift),
// so boxes shorter than two cut-offs (S-7 has L_x = 2.5 D) are handled exactly, including
// a grain's interaction with its own images (stored once, as j == i with a positive shift).
// Positions are wrapped into the box only at a rebuild, so shifts stay valid in between.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/grains.hpp"
#include "core/vec.hpp"

namespace sedonset {

/// One half list in CSR form: the partners of i are j[start[i] .. start[i+1]), each with
/// the image code of the shift to add to x_j; each interacting (pair, image) appears once,
/// under either of its two grains. Slots: a pass over the pairs of grain i sums the
/// results for i itself in a register and writes the result for j to slot mirror[q];
/// the slots of the pairs that name grain i as partner are row[i] .. row[i+1].
struct PairList {
  std::vector<std::uint32_t> start;
  std::vector<std::uint32_t> j;
  std::vector<std::uint8_t> image;  ///< index into NeighborLists::shift()
  std::vector<std::uint32_t> row;
  std::vector<std::uint32_t> mirror;
  /// Names this filling of the list: no other build or load of a list of the same
  /// dimension in the process has the same stamp (one counter per NeighborLists<D>), so
  /// data kept per pair (PackingScratch's partner data, used by one Engine<D>) knows when
  /// it is stale.
  std::uint64_t stamp = 0;
  std::size_t pairs() const { return j.size(); }
  std::size_t slots() const { return j.size(); }
};

/// A pair as the reference finder and the tests see it: i ≤ j, integer image (kx, ky).
struct PairKey {
  std::uint32_t i, j;
  int kx, ky;
  friend bool operator<(const PairKey& a, const PairKey& b) {
    if (a.i != b.i) return a.i < b.i;
    if (a.j != b.j) return a.j < b.j;
    if (a.kx != b.kx) return a.kx < b.kx;
    return a.ky < b.ky;
  }
  friend bool operator==(const PairKey& a, const PairKey& b) {
    return a.i == b.i && a.j == b.j && a.kx == b.kx && a.ky == b.ky;
  }
};

template <int D>
class NeighborLists {
 public:
  static constexpr int kMaxImage = 7;     ///< |k| ≤ 7 per periodic axis: fits a uint8 code
  static constexpr int kCellsPerCut = 2;  ///< cells per list cut-off along each axis

  /// contact_cut, probe_cut: largest centre distance that can matter for each list
  /// (probe_cut = 0: no probe list). skin: extra distance so the lists stay valid until
  /// some grain has moved skin/2.
  NeighborLists(double contact_cut, double probe_cut, double skin);

  /// Wraps positions into the box (updating image flags), rebuilds both lists and
  /// remembers the positions for the displacement check. Allocates only when growing.
  void build(Grains<D>& g, const Box<D>& box);

  /// Threads for build() and needs_rebuild() (see core/parallel.hpp); the lists do not
  /// depend on it.
  void set_threads(int threads) { threads_ = threads; }

  /// True when some grain moved more than skin/2 since the last build.
  bool needs_rebuild(const Grains<D>& g) const;
  /// The same test when the caller has taken max_i |x_i − x_build_i|² itself (in a pass
  /// over the grains it makes anyway) for n grains; x_build() is empty or of another size
  /// when the lists were built for other grains, and then the answer is true.
  bool needs_rebuild(double max_moved2, std::size_t n) const {
    return x_build_.size() != n || max_moved2 > 0.25 * skin_ * skin_;
  }
  /// The positions at the last build.
  const std::vector<Vec<D>>& x_build() const { return x_build_; }

  const PairList& contact() const { return contact_; }
  const PairList& probe() const { return probe_; }
  const Vec<D>& shift(std::uint8_t code) const { return shift_[code]; }
  static int image_x(std::uint8_t code) { return code % (2 * kMaxImage + 1) - kMaxImage; }
  static int image_y(std::uint8_t code) { return D == 3 ? code / (2 * kMaxImage + 1) - kMaxImage : 0; }
  double contact_cut() const { return contact_cut_; }
  double probe_cut() const { return probe_cut_; }
  double skin() const { return skin_; }
  long builds() const { return builds_; }

  /// Grain indices in cell order as of the last build: the permutation that makes grains
  /// that are close in space close in memory (spatial sorting).
  const std::vector<std::uint32_t>& cell_order() const { return cell_items_; }

  /// The lists of the last build, for checkpoints (core/state_io.hpp): both lists, the
  /// build's positions and cell order, and the build count; enough for the next step to
  /// be the one the saved run would have made. Loading checks every index against the
  /// n grains (StateError), so a damaged file cannot make a pass read out of range.
  template <class A>
  void transfer(A& a, std::size_t n) {
    for (PairList* l : {&contact_, &probe_}) {
      const char* tag = l == &contact_ ? "lists.contact." : "lists.probe.";
      a.field(std::string(tag) + "start", l->start);
      a.field(std::string(tag) + "j", l->j);
      a.field(std::string(tag) + "image", l->image);
    }
    a.field("lists.x_build", x_build_);
    a.field("lists.cell_order", cell_items_);
    a.field("lists.builds", builds_);
    if constexpr (A::kLoading) {
      const std::string why = after_load(n);
      if (!why.empty()) a.invalid("neighbor lists: " + why);
    }
  }

  /// Fills row and mirror of a freshly filled half list (this one's, or a sub-list of
  /// it, core/near_list.hpp) and gives it a new stamp.
  void index_rows(PairList& l);

  /// Every pair from a list, as sorted keys with i ≤ j (for tests).
  std::vector<PairKey> keys(const PairList& list) const;

  /// O(N²·images) reference: every (i ≤ j, image) with |r_ij| < cut, sorted.
  static std::vector<PairKey> brute_force(const Grains<D>& g, const Box<D>& box, double cut);

 private:
  static std::uint8_t encode(int kx, int ky) {
    return static_cast<std::uint8_t>((kx + kMaxImage) + (D == 3 ? (2 * kMaxImage + 1) * (ky + kMaxImage) : 0));
  }

  /// Number of the cell at integer coordinates c (see build_stencil).
  std::size_t cell_index(const int* c) const {
    const std::uint32_t col = static_cast<std::uint32_t>(D == 3 ? c[0] + nc_[0] * c[1] : c[0]);
    return static_cast<std::size_t>(column_rank_[col]) * static_cast<std::size_t>(nc_[kZ<D>]) +
           static_cast<std::size_t>(c[kZ<D>]);
  }
  /// The per-cell stencils for a grid of nc cells with the given reach (in cells).
  void build_stencil(const int* nc, const int* reach, bool half_stencil, double list_cut, double min_cell);
  /// Checks lists just loaded for n grains and rebuilds their slots (row, mirror: a
  /// function of start and j); returns what is wrong ("" when nothing is).
  std::string after_load(std::size_t n);

  double contact_cut_, probe_cut_, skin_;
  int threads_ = 1;
  long builds_ = 0;
  struct Part {  // one thread's share of a build
    PairList contact, probe;
    std::vector<double> r2;  // a row's probe pairs' squared distances
  };
  std::vector<Part> parts_;
  PairList contact_, probe_;
  std::vector<std::uint32_t> fill_;
  std::vector<Vec<D>> shift_;
  std::vector<Vec<D>> x_build_;
  // Cell scratch, kept to avoid allocation on rebuild.
  std::vector<std::uint32_t> cell_of_, cell_start_, cell_items_, cell_fill_;
  struct StencilEntry {
    std::uint32_t cell, cell_end;  ///< cells cell .. cell_end − 1 of one column (consecutive numbers)
    std::uint8_t code;
    bool filter;          ///< apply the j > i rule (own cell, or any cell of the full stencil)
    bool positive_shift;  ///< the image keeps a grain's pair with itself (j == i)
  };
  std::array<int, 2 * D + 1> stencil_key_{};  // nc, reach, half flag of the cached stencil
  int nc_[D]{};
  std::vector<std::uint32_t> column_rank_, column_at_rank_;
  std::vector<std::uint32_t> stencil_start_;
  std::vector<std::uint32_t> stencil_cells_;  // per cell: the cells its stencil covers
  std::vector<StencilEntry> stencil_;
};

extern template class NeighborLists<2>;
extern template class NeighborLists<3>;

}  // namespace sedonset
