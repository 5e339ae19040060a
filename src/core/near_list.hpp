// The contact list's near rows: no work on what does not change. The contact
// list holds every pair within D_l + skin, in a dense bed about twice the pairs that
// touch, and the contact pass would test each one at every step. The near rows keep, of
// each row, the pairs closer than D_ij + margin (D_ij = (d_i + d_j)/2), in the row's
// order: a pair left out is further apart than D_ij + margin, so it cannot touch before
// some grain has moved margin/2. They are a half list of their own, with their own slots
// and a copy of the per-pair constants, so the pass and its slot sums touch only them;
// they are taken again when a grain has moved margin/2, or when the list is rebuilt.
//
// The forces keep every bit. A pass over the near rows sums the same touching pairs in
// the same order as a pass over the whole rows. Each grain's slots are the subsequence of
// its list slots, in the same order, and those left out would hold +0 (apart pairs): a
// sum that starts at +0 cannot be −0 (x + y is −0 only when both are), so adding +0 to it
// changes no bit, and leaving it out gives the same sum.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/grains.hpp"
#include "core/neighbor_list.hpp"
#include "core/parallel.hpp"
#include "core/vec.hpp"

namespace sedonset {

template <int D>
class NearRows {
 public:
  /// The near rows as a half list with slots (PairList), and per near pair its index in
  /// the contact list (where its Cundall–Strack spring is kept) and the list's 1/D_ij
  /// and m_ij of that pair.
  const PairList& list() const { return rows_; }
  const std::vector<std::uint32_t>& q() const { return q_; }
  /// Per pair of the rows, the grain whose row holds it (its i), so that a pass can go
  /// over the pairs in one flat loop.
  const std::vector<std::uint32_t>& row_of() const { return row_of_; }
  const std::vector<double>& inv_dij() const { return inv_dij_; }
  const std::vector<double>& mass() const { return mass_; }

  /// Whether the last take gave the whole list (a floor of 0, or a margin at the
  /// ceiling): then the caller passes over the list itself, and no rows were copied.
  bool whole() const { return whole_; }

  /// Whether the rows still hold: taken from this filling of `list`, for n grains, and
  /// (unless whole) no grain has moved margin/2 since, with a relative slack of 10^-6,
  /// far above the rounding of a distance, given max_i |x_i − x_at_i|² (see moved2).
  bool valid(const PairList& list, std::size_t n, double moved2) const {
    if (stamp_ != list.stamp || x_at_.size() != n) return false;
    const double limit = 0.5 * margin_ * (1.0 - 1e-6);
    return whole_ || moved2 < limit * limit;
  }
  /// |x_i − x_i at the take|² (0 before any take), for the caller's pass over the grains.
  double moved2(const Grains<D>& g, std::size_t i) const { return i < x_at_.size() ? norm2(g.x[i] - x_at_[i]) : 0.0; }

  /// Whether, given max_i |x_i − x_at_i|² (see moved2), no grain can have moved more than
  /// `reach` since the list's build, by the triangle inequality |x − x_build| ≤
  /// |x − x_at| + |x_at − x_build|, the second term's maximum taken at the take. A
  /// relative slack of 10^-9, far above the rounding of the distances, keeps the bound an
  /// upper one. So the rebuild test (max_i |x_i − x_build_i| > skin/2) needs its own pass
  /// over x_build only when this says false. false unless the rows were taken, thin,
  /// from this filling of `list` for n grains.
  bool within_since_build(const PairList& list, std::size_t n, double moved2, double reach) const {
    if (whole_ || stamp_ != list.stamp || x_at_.size() != n) return false;
    const double bound = (std::sqrt(moved2) + from_build_) * (1.0 + 1e-9);
    return bound < reach * (1.0 - 1e-9);
  }

  /// Steps between takes that the margin aims at: a take costs about two contact passes
  /// over the whole list, so one every 50 steps costs a few per cent of the passes.
  static constexpr double kStepsPerTake = 50.0;

  /// Takes the rows of `list` (shifts from `lists`, its per-pair constants inv_dij and
  /// mass) at step `step`, given moved2 as for valid(), and calls left_out(q) for each
  /// pair of the list that the rows leave out. The margin adapts to the bed's motion:
  /// the fastest grain's speed since the last take (its displacement over the steps
  /// between) sets the margin that would last kStepsPerTake steps at that speed, kept
  /// within [floor, ceiling]. A settled bed gets the floor, thin rows that last long; a
  /// fast one the ceiling, the whole list, taken again only when the list is rebuilt.
  /// floor = 0: the whole list, always.
  template <class LeftOut>
  void take(const PairList& list, NeighborLists<D>& lists, const Grains<D>& g, const std::vector<double>& inv_dij,
            const std::vector<double>& mass, double floor, double ceiling, long step, double moved2, int team,
            LeftOut&& left_out) {
    const double steps = static_cast<double>(std::max(1L, step - step_at_));
    const double wanted = takes_ == 0 ? floor : 2.0 * std::sqrt(moved2) / steps * kStepsPerTake;
    margin_ = std::clamp(wanted, floor, std::max(floor, ceiling));
    whole_ = floor == 0.0 || margin_ >= ceiling;
    x_at_.assign(g.x.begin(), g.x.end());
    stamp_ = list.stamp;
    step_at_ = step;
    ++takes_;
    if (whole_) return;
    const double margin = margin_;
    const std::size_t n = g.size();
    const std::vector<Vec<D>>& x_build = lists.x_build();
    from_build_ = x_build.size() != n
                      ? std::numeric_limits<double>::infinity()
                      : std::sqrt(parallel_max(team, n, [&](std::size_t i) { return norm2(x_at_[i] - x_build[i]); }));
    auto near = [&](std::size_t i, std::uint32_t p) {
      const std::uint32_t jj = list.j[p];
      const double reach = 0.5 * (g.diameter[i] + g.diameter[jj]) + margin;
      return norm2(g.x[i] - (g.x[jj] + lists.shift(list.image[p]))) < reach * reach;
    };
    rows_.start.assign(n + 1, 0);
    parallel_for(team, n, [&](std::size_t i) {
      std::uint32_t c = 0;
      for (std::uint32_t p = list.start[i]; p < list.start[i + 1]; ++p) c += near(i, p) ? 1 : 0;
      rows_.start[i + 1] = c;
    });
    for (std::size_t i = 0; i < n; ++i) rows_.start[i + 1] += rows_.start[i];
    const std::size_t m = rows_.start[n];
    rows_.j.resize(m), rows_.image.resize(m), q_.resize(m), row_of_.resize(m), inv_dij_.resize(m), mass_.resize(m);
    parallel_for(team, n, [&](std::size_t i) {
      std::uint32_t k = rows_.start[i];
      for (std::uint32_t p = list.start[i]; p < list.start[i + 1]; ++p) {
        if (!near(i, p)) {
          left_out(p);
          continue;
        }
        rows_.j[k] = list.j[p], rows_.image[k] = list.image[p], q_[k] = p, row_of_[k] = static_cast<std::uint32_t>(i);
        inv_dij_[k] = inv_dij[p], mass_[k] = mass[p];
        ++k;
      }
    });
    lists.index_rows(rows_);
  }

  /// Takes so far, and the margin of the last (D).
  long takes() const { return takes_; }
  double margin() const { return margin_; }

 private:
  PairList rows_;
  std::vector<std::uint32_t> q_, row_of_;
  std::vector<double> inv_dij_, mass_;
  std::vector<Vec<D>> x_at_;
  std::uint64_t stamp_ = 0;  // the stamp of the list they were taken from (0: none)
  double margin_ = 0.0;
  double from_build_ = 0.0;  // max_i |x_at_i − x_build_i| at the last thin take
  bool whole_ = true;
  long step_at_ = 0;  // the step of the last take
  long takes_ = 0;
};

}  // namespace sedonset
