#include "core/neighbor_list.hpp"

#include "core/parallel.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sedonset {

template <int D>
NeighborLists<D>::NeighborLists(double contact_cut, double probe_cut, double skin)
    : contact_cut_(contact_cut), probe_cut_(probe_cut), skin_(skin) {
  const int n_codes = D == 3 ? (2 * kMaxImage + 1) * (2 * kMaxImage + 1) : 2 * kMaxImage + 1;
  shift_.resize(static_cast<std::size_t>(n_codes));
}

template <int D>
void NeighborLists<D>::build(Grains<D>& g, const Box<D>& box) {
  constexpr int P = Box<D>::kPeriodic;
  const std::size_t n = g.size();

  // Wrap, counting crossings in the image flags.
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < P; ++k) {
      const double L = box.length[k];
      const double w = std::floor(g.x[i][k] / L);
      if (w != 0.0) {
        g.x[i][k] -= w * L;
        g.image[i][k] += static_cast<std::int32_t>(w);
      }
      if (g.x[i][k] >= L) g.x[i][k] = 0.0;
    }
  }
  for (std::size_t c = 0; c < shift_.size(); ++c) {
    const auto code = static_cast<std::uint8_t>(c);
    Vec<D> s{};
    s[0] = image_x(code) * box.length[0];
    if constexpr (D == 3) s[1] = image_y(code) * box.length[1];
    shift_[c] = s;
  }

  // Cell grid: cells about half the list cut-off wide (a stencil of 5³ half-width cells
  // holds ~40 % fewer candidates than 3³ full-width ones); the stencil reaches as many
  // cells as needed, so a box narrower than the cut-off still finds every image.
  const double list_cut = std::max(contact_cut_, probe_cut_) + skin_;
  const double cell_target = list_cut / kCellsPerCut;
  int nc[D], reach[D];
  double cs[D], lo[D];
  for (int k = 0; k < P; ++k) {
    nc[k] = std::max(1, static_cast<int>(std::floor(box.length[k] / cell_target)));
    cs[k] = box.length[k] / nc[k];
    reach[k] = static_cast<int>(std::ceil(list_cut / cs[k]));
    if (reach[k] > kMaxImage * nc[k])
      throw std::invalid_argument("box length " + std::to_string(box.length[k]) +
                                  " is too short for the neighbor cut-off " + std::to_string(list_cut));
    lo[k] = 0.0;
  }
  {
    constexpr int Z = kZ<D>;
    double zlo = 0.0, zhi = 0.0;
    if (n > 0) {
      zlo = zhi = g.x[0][Z];
      for (std::size_t i = 1; i < n; ++i) {
        zlo = std::min(zlo, g.x[i][Z]);
        zhi = std::max(zhi, g.x[i][Z]);
      }
    }
    long lateral = 1;
    for (int k = 0; k < P; ++k) lateral *= nc[k];
    // A grain thrown far up must not create millions of empty cells: cap the layers.
    const long max_layers = std::max<long>(1, 4 * static_cast<long>(n) / lateral + 1);
    nc[Z] = static_cast<int>(std::clamp<long>(static_cast<long>(std::floor((zhi - zlo) / cell_target)), 1, max_layers));
    cs[Z] = std::max(cell_target, (zhi - zlo) / nc[Z]);
    lo[Z] = zlo;
    reach[Z] = std::min(nc[Z] - 1, static_cast<int>(std::ceil(list_cut / cs[Z])));
  }
  std::size_t n_cells = 1;
  for (int k = 0; k < D; ++k) n_cells *= static_cast<std::size_t>(nc[k]);

  auto cell_coord = [&](const Vec<D>& p, int k) {
    return std::clamp(static_cast<int>((p[k] - lo[k]) / cs[k]), 0, nc[k] - 1);
  };

  // When every periodic axis has at least 2·reach + 1 cells, each neighbouring cell is
  // reached by exactly one stencil offset, so half the stencil suffices: the forward
  // cells in full, and in a grain's own cell only the partners with a larger index.
  // Narrower boxes take the full stencil, where one cell recurs under several images.
  bool half_stencil = true;
  for (int k = 0; k < P; ++k) half_stencil = half_stencil && nc[k] >= 2 * reach[k] + 1;

  // The stencil of every cell: (cell, image code, own-cell flag). Offsets whose nearest
  // point lies beyond the cut-off are dropped (measured with the smallest cell size, so
  // the stencil depends on the cell counts only and is reused while they stay the same).
  std::array<int, 2 * D + 1> key{};
  std::copy(nc, nc + D, key.begin());
  std::copy(reach, reach + D, key.begin() + D);
  key[2 * D] = half_stencil ? 1 : 0;
  if (key != stencil_key_) {
    stencil_key_ = key;
    build_stencil(nc, reach, half_stencil, list_cut, cell_target);
  }

  // Counting sort of grains into cells.
  cell_of_.resize(n);
  cell_start_.assign(n_cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    int c[D];
    for (int k = 0; k < D; ++k) c[k] = cell_coord(g.x[i], k);
    cell_of_[i] = static_cast<std::uint32_t>(cell_index(c));
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  cell_fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) cell_items_[cell_fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  std::size_t fullest = 0;  // grains in the fullest cell: bounds a row's candidates
  for (std::size_t c = 0; c < n_cells; ++c)
    fullest = std::max<std::size_t>(fullest, cell_start_[c + 1] - cell_start_[c]);

  const double cc2 = (contact_cut_ + skin_) * (contact_cut_ + skin_);
  const double pc2 = probe_cut_ > 0.0 ? (probe_cut_ + skin_) * (probe_cut_ + skin_) : -1.0;

  // Each (pair, image) once, in half lists. Threads take blocks of grains and fill
  // private lists; a grain's row depends only on the cells, so the joined lists are the
  // same for any split.
  const int T = team_size(threads_, n);
  if (static_cast<int>(parts_.size()) < T) parts_.resize(static_cast<std::size_t>(T));
  contact_.start.assign(n + 1, 0);
  probe_.start.assign(n + 1, 0);
  // The inner loop appends without branching: every candidate is written at the end of
  // both lists, and each end advances only when the candidate is within that list's
  // cut-off (the order of the pairs is that of the candidates, as with push_back).
  // Without a probe list (probe_cut = 0) they are written to the contact list only.
  // When the contact cut-off is the shorter, the contact row is the probe row's pairs
  // within it, in the same order: it is taken from the probe row, so the candidates
  // (≈ 5 for each probe pair) are written to one list only.
  // Room for all of a grain's candidates (at most its stencil's cells times the fullest
  // cell's count) is made before its row, so the loop keeps its pointers in registers.
  auto fill = [&](int t) {
    Part& part = parts_[static_cast<std::size_t>(t)];
    for (PairList* l : {&part.contact, &part.probe}) {
      l->j.resize(l->j.capacity());
      l->image.resize(l->image.capacity());
    }
    auto room = [](PairList& l, std::size_t need) {
      if (l.j.size() >= need) return;
      const std::size_t grown = std::max(need, 2 * l.j.size());
      l.j.resize(grown);
      l.image.resize(grown);
    };
    const Vec<D>* const x = g.x.data();
    const double contact_r2 = cc2, probe_r2 = pc2;  // locals: the byte stores below may alias any capture
    const bool nested = contact_r2 <= probe_r2;     // every contact pair is a probe pair
    const bool probe = probe_r2 > 0.0;              // no probe list: candidates go to one list
    const std::uint32_t* const items = cell_items_.data();
    const std::uint32_t* const cstart = cell_start_.data();
    std::size_t n_contact = 0, n_probe = 0;  // pairs so far in this share
    for (std::size_t i = block_begin(n, t, T); i < block_begin(n, t + 1, T); ++i) {
      const std::uint32_t cell = cell_of_[i];
      const std::uint32_t s0 = stencil_start_[cell], s1 = stencil_start_[cell + 1];
      const std::size_t candidates = stencil_cells_[cell] * fullest;  // at most
      room(part.contact, n_contact + candidates);
      if (probe) room(part.probe, n_probe + candidates);
      std::uint32_t* const cj = part.contact.j.data();
      std::uint8_t* const cimg = part.contact.image.data();
      std::uint32_t* const pj = part.probe.j.data();
      std::uint8_t* const pimg = part.probe.image.data();
      const std::size_t c0 = n_contact, p0 = n_probe;
      const Vec<D> xi = x[i];
      // Every candidate of the row, in stencil and cell order, to `take(j, code, r²)`.
      auto scan = [&](auto&& take) {
        for (std::uint32_t s = s0; s < s1; ++s) {
          const StencilEntry& st = stencil_[s];
          const Vec<D> xs = xi - shift_[st.code];
          const std::uint8_t code = st.code;
          for (std::uint32_t q = cstart[st.cell], qe = cstart[st.cell_end]; q < qe; ++q) {
            const std::uint32_t j = items[q];
            // Half list: each (pair, image) once; a grain's own images once, positive shift.
            if (st.filter && (j < i || (j == i && !st.positive_shift))) continue;
            take(j, code, norm2(xs - x[j]));
          }
        }
      };
      if (nested) {
        if (part.r2.size() < candidates) part.r2.resize(candidates);
        double* const pr2 = part.r2.data();  // the row's probe pairs, from 0
        scan([&](std::uint32_t j, std::uint8_t code, double r2) {
          pj[n_probe] = j;
          pimg[n_probe] = code;
          pr2[n_probe - p0] = r2;
          n_probe += r2 < probe_r2 ? 1 : 0;
        });
        for (std::size_t k = p0; k < n_probe; ++k) {
          cj[n_contact] = pj[k];
          cimg[n_contact] = pimg[k];
          n_contact += pr2[k - p0] < contact_r2 ? 1 : 0;
        }
      } else if (!probe) {
        scan([&](std::uint32_t j, std::uint8_t code, double r2) {
          cj[n_contact] = j;
          cimg[n_contact] = code;
          n_contact += r2 < contact_r2 ? 1 : 0;
        });
      } else {
        scan([&](std::uint32_t j, std::uint8_t code, double r2) {
          pj[n_probe] = j;
          pimg[n_probe] = code;
          n_probe += r2 < probe_r2 ? 1 : 0;
          cj[n_contact] = j;
          cimg[n_contact] = code;
          n_contact += r2 < contact_r2 ? 1 : 0;
        });
      }
      contact_.start[i + 1] = static_cast<std::uint32_t>(n_contact - c0);
      probe_.start[i + 1] = static_cast<std::uint32_t>(n_probe - p0);
    }
    part.contact.j.resize(n_contact);
    part.contact.image.resize(n_contact);
    part.probe.j.resize(n_probe);
    part.probe.image.resize(n_probe);
  };
  for (PairList* l : {&contact_, &probe_}) l->start[0] = 0;
  if (T == 1) {
    fill(0);
    // One share is the whole list: swap it in (the old buffers are reused next build).
    std::swap(contact_.j, parts_[0].contact.j);
    std::swap(contact_.image, parts_[0].contact.image);
    std::swap(probe_.j, parts_[0].probe.j);
    std::swap(probe_.image, parts_[0].probe.image);
    for (PairList* l : {&contact_, &probe_})
      for (std::size_t i = 0; i < n; ++i) l->start[i + 1] += l->start[i];
  } else {
#pragma omp parallel num_threads(T)
    fill(omp_get_thread_num());
    for (PairList* l : {&contact_, &probe_}) {
      for (std::size_t i = 0; i < n; ++i) l->start[i + 1] += l->start[i];
      l->j.resize(l->start[n]);
      l->image.resize(l->start[n]);
    }
#pragma omp parallel num_threads(T)
    {
      const int t = omp_get_thread_num();
      const std::size_t i0 = block_begin(n, t, T);
      const Part& part = parts_[static_cast<std::size_t>(t)];
      std::copy(part.contact.j.begin(), part.contact.j.end(), contact_.j.begin() + contact_.start[i0]);
      std::copy(part.contact.image.begin(), part.contact.image.end(), contact_.image.begin() + contact_.start[i0]);
      std::copy(part.probe.j.begin(), part.probe.j.end(), probe_.j.begin() + probe_.start[i0]);
      std::copy(part.probe.image.begin(), part.probe.image.end(), probe_.image.begin() + probe_.start[i0]);
    }
  }
  index_rows(contact_);
  index_rows(probe_);
  x_build_.assign(g.x.begin(), g.x.end());
  ++builds_;
}

template <int D>
void NeighborLists<D>::build_stencil(const int* nc, const int* reach, bool half_stencil, double list_cut,
                                     double min_cell) {
  std::size_t n_cells = 1;
  for (int k = 0; k < D; ++k) n_cells *= static_cast<std::size_t>(nc[k]);
  // Cells are numbered column by column (z fastest: a bed is only a few cells deep), the
  // columns along a Morton curve, so cells that are near in space are near in number,
  // in boxes of any size; the spatial sort (cell_order) inherits this locality.
  const std::uint32_t n_cols = static_cast<std::uint32_t>(D == 3 ? nc[0] * nc[1] : nc[0]);
  column_at_rank_.resize(n_cols);
  for (std::uint32_t c = 0; c < n_cols; ++c) column_at_rank_[c] = c;
  auto morton = [&](std::uint32_t col) {
    const std::uint32_t cx = col % static_cast<std::uint32_t>(nc[0]);
    const std::uint32_t cy = col / static_cast<std::uint32_t>(nc[0]);
    std::uint64_t m = 0;
    for (int b = 0; b < 16; ++b)
      m |= (std::uint64_t{(cx >> b) & 1u} << (2 * b)) | (std::uint64_t{(cy >> b) & 1u} << (2 * b + 1));
    return m;
  };
  std::sort(column_at_rank_.begin(), column_at_rank_.end(),
            [&](std::uint32_t a, std::uint32_t b) { return morton(a) < morton(b); });
  column_rank_.resize(n_cols);
  for (std::uint32_t r = 0; r < n_cols; ++r) column_rank_[column_at_rank_[r]] = r;
  for (int k = 0; k < D; ++k) nc_[k] = nc[k];
  const int ry = D == 3 ? reach[1] : 0;
  auto gap = [&](int d) { return std::max(0, std::abs(d) - 1) * min_cell; };
  stencil_start_.assign(n_cells + 1, 0);
  stencil_cells_.assign(n_cells, 0);
  stencil_.clear();
  for (std::size_t cell = 0; cell < n_cells; ++cell) {
    int ci[D];
    const std::uint32_t col = column_at_rank_[cell / static_cast<std::size_t>(nc[kZ<D>])];
    ci[0] = static_cast<int>(col % static_cast<std::uint32_t>(nc[0]));
    if constexpr (D == 3) ci[1] = static_cast<int>(col / static_cast<std::uint32_t>(nc[0]));
    ci[kZ<D>] = static_cast<int>(cell % static_cast<std::size_t>(nc[kZ<D>]));
    // Column by column (z innermost): the cells of one column that a grain reaches are
    // consecutive cell numbers, so their grains are one range of cell_items_, and one
    // entry covers them (cells that filter differently get entries of their own).
    for (int dy = -ry; dy <= ry; ++dy) {
      int ky = 0, cy = 0;
      if constexpr (D == 3) {
        const int u = ci[1] + dy;
        ky = (u >= 0 ? u : u - nc[1] + 1) / nc[1];  // floor division
        cy = u - ky * nc[1];
      }
      for (int dx = -reach[0]; dx <= reach[0]; ++dx) {
        const int u = ci[0] + dx;
        const int kx = (u >= 0 ? u : u - nc[0] + 1) / nc[0];
        bool open = false;  // whether the last entry is this column's, open for the next cell
        for (int dz = -reach[kZ<D>]; dz <= reach[kZ<D>]; ++dz) {
          const int cz = ci[kZ<D>] + dz;
          if (cz < 0 || cz >= nc[kZ<D>]) continue;
          double g2 = gap(dx) * gap(dx) + gap(dz) * gap(dz);
          if constexpr (D == 3) g2 += gap(dy) * gap(dy);
          if (g2 >= list_cut * list_cut) {
            open = false;
            continue;
          }
          const bool own = dx == 0 && dy == 0 && dz == 0;
          const bool forward = dz > 0 || (dz == 0 && (dy > 0 || (dy == 0 && dx > 0)));
          if (half_stencil && !own && !forward) {
            open = false;
            continue;
          }
          int c[D];
          c[0] = u - kx * nc[0];
          if constexpr (D == 3) c[1] = cy;
          c[kZ<D>] = cz;
          const auto at = static_cast<std::uint32_t>(cell_index(c));
          // In the full stencil every visit filters by index; in the half one only the own cell.
          const bool filter = !half_stencil || own;
          if (open && !own && stencil_.back().filter == filter && stencil_.back().cell_end == at) {
            ++stencil_.back().cell_end;
          } else {
            stencil_.push_back({at, at + 1, encode(kx, ky), filter, kx > 0 || (kx == 0 && ky > 0)});
          }
          open = !own;  // the own cell's entry stays alone (it alone tests j > i in the half stencil)
        }
      }
    }
    stencil_start_[cell + 1] = static_cast<std::uint32_t>(stencil_.size());
    std::uint32_t cells = 0;
    for (std::uint32_t s = stencil_start_[cell]; s < stencil_start_[cell + 1]; ++s)
      cells += stencil_[s].cell_end - stencil_[s].cell;
    stencil_cells_[cell] = cells;
  }
}

template <int D>
std::string NeighborLists<D>::after_load(std::size_t n) {
  for (PairList* l : {&contact_, &probe_}) {
    const char* name = l == &contact_ ? "contact list" : "probe list";
    if (l->start.size() != n + 1) return std::string(name) + " is not for " + std::to_string(n) + " grains";
    if (l->image.size() != l->j.size()) return std::string(name) + ": images and partners differ in number";
    if (l->start[0] != 0 || l->start[n] != l->j.size()) return std::string(name) + ": rows do not span the pairs";
    for (std::size_t i = 0; i < n; ++i)
      if (l->start[i + 1] < l->start[i]) return std::string(name) + ": rows out of order";
    for (std::size_t q = 0; q < l->j.size(); ++q)
      if (l->j[q] >= n || l->image[q] >= shift_.size()) return std::string(name) + ": a pair out of range";
    index_rows(*l);
  }
  if (x_build_.size() != n) return "build positions are not for " + std::to_string(n) + " grains";
  if (cell_items_.size() != n) return "cell order is not for " + std::to_string(n) + " grains";
  std::vector<char> seen(n, 0);
  for (std::uint32_t i : cell_items_) {
    if (i >= n || seen[i]) return "cell order is not a permutation";
    seen[i] = 1;
  }
  if (builds_ < 1) return "no build";
  return "";
}

template <int D>
void NeighborLists<D>::index_rows(PairList& l) {
  const std::size_t n = l.start.size() - 1;
  // Slots of grain j: the pairs that name it as partner, in the order of their first grain.
  l.row.assign(n + 1, 0);
  for (std::uint32_t q = 0; q < l.pairs(); ++q) ++l.row[l.j[q] + 1];
  for (std::size_t i = 0; i < n; ++i) l.row[i + 1] += l.row[i];
  fill_.assign(l.row.begin(), l.row.end() - 1);
  l.mirror.resize(l.pairs());
  for (std::uint32_t q = 0; q < l.pairs(); ++q) l.mirror[q] = fill_[l.j[q]]++;
  static std::atomic<std::uint64_t> fillings{0};
  l.stamp = ++fillings;
}

template <int D>
bool NeighborLists<D>::needs_rebuild(const Grains<D>& g) const {
  if (x_build_.size() != g.size()) return true;
  return needs_rebuild(
      parallel_max(team_size(threads_, g.size()), g.size(), [&](std::size_t i) { return norm2(g.x[i] - x_build_[i]); }),
      g.size());
}

template <int D>
std::vector<PairKey> NeighborLists<D>::keys(const PairList& list) const {
  std::vector<PairKey> out;
  out.reserve(list.pairs());
  for (std::size_t i = 0; i + 1 < list.start.size(); ++i)
    for (std::uint32_t p = list.start[i]; p < list.start[i + 1]; ++p) {
      const auto ii = static_cast<std::uint32_t>(i), jj = list.j[p];
      const int kx = image_x(list.image[p]), ky = image_y(list.image[p]);
      // (i, j, k) and (j, i, −k) are the same pair: r_ji = −r_ij.
      if (jj < ii)
        out.push_back({jj, ii, -kx, -ky});
      else
        out.push_back({ii, jj, kx, ky});
    }
  std::sort(out.begin(), out.end());
  return out;
}

template <int D>
std::vector<PairKey> NeighborLists<D>::brute_force(const Grains<D>& g, const Box<D>& box, double cut) {
  std::vector<PairKey> out;
  const int kx_max = static_cast<int>(std::ceil(cut / box.length[0])) + 1;
  const int ky_max = D == 3 ? static_cast<int>(std::ceil(cut / box.length[1])) + 1 : 0;
  for (std::uint32_t i = 0; i < g.size(); ++i)
    for (std::uint32_t j = i; j < g.size(); ++j)
      for (int kx = -kx_max; kx <= kx_max; ++kx)
        for (int ky = -ky_max; ky <= ky_max; ++ky) {
          if (i == j && !(kx > 0 || (kx == 0 && ky > 0))) continue;
          Vec<D> s{};
          s[0] = kx * box.length[0];
          if constexpr (D == 3) s[1] = ky * box.length[1];
          if (norm2(g.x[i] - (g.x[j] + s)) < cut * cut) out.push_back({i, j, kx, ky});
        }
  std::sort(out.begin(), out.end());
  return out;
}

template class NeighborLists<2>;
template class NeighborLists<3>;

}  // namespace sedonset
