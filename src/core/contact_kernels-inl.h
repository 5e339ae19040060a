// The contact laws' bodies (see core/contact_kernels.hpp), written once and compiled in
// two places: in sedonset::kernel for double (contact_kernels.hpp includes this file
// there), and in each Highway target's namespace for that target's vectors
// (contact_simd-inl.h), so that Highway's per-target code generation applies to them as
// to its own. No include guard: each includer includes it once, inside a namespace, with
// SEDONSET_KERNEL defined. Arrays of Dim components hold a vector; a spin has S = 1
// (disks, about y) or 3 (spheres) components. Reduced units (MODEL.md §1).

/// The laws' parameters and the constants their expressions use, the same in every lane.
template <class T>
struct Params {
  T K;      ///< normal stiffness, m g'
  T gamma;  ///< damping rate γ, 1/t0 (times the reduced mass)
  T mu;     ///< Coulomb coefficient μ (Cundall–Strack)
  T dt;     ///< time step, t0
  T zero, one, three;
  T tiny;  ///< 10^-12: below it a spring's turn is too small to restore its length
};

/// a·b, summed from zero in component order (Vec's dot: the leading 0 + a_0 b_0 turns a
/// −0 product into +0).
template <int Dim, class T>
SEDONSET_KERNEL T dot(const T* a, const T* b, const T& zero) {
  T s = zero;
  for (int c = 0; c < Dim; ++c) s = Add(s, Mul(a[c], b[c]));
  return s;
}

/// a × b into out: three components for spheres; for disks the out-of-plane a0 b1 − a1 b0
/// of the (x, z) plane (core/vec.hpp's cross).
template <int Dim, class T>
SEDONSET_KERNEL void cross(const T* a, const T* b, T* out) {
  if constexpr (Dim == 3) {
    out[0] = Sub(Mul(a[1], b[2]), Mul(a[2], b[1]));
    out[1] = Sub(Mul(a[2], b[0]), Mul(a[0], b[2]));
    out[2] = Sub(Mul(a[0], b[1]), Mul(a[1], b[0]));
  } else {
    out[0] = Sub(Mul(a[0], b[1]), Mul(a[1], b[0]));
  }
}

/// A pair at separation d = x_i − x_j with r² = |d|²: the unit normal n = d/r from j to
/// i, and the overlap fraction ξ = 1 − r/D_ij (returned; positive while they touch).
template <int Dim, class T>
SEDONSET_KERNEL T overlap(const T* d, const T& r2, const T& inv_dij, const Params<T>& p, T* n) {
  const T r = Sqrt(r2);
  const T inv = Div(p.one, r);
  for (int c = 0; c < Dim; ++c) n[c] = Mul(d[c], inv);
  return Sub(p.one, Mul(r, inv_dij));
}

/// The normal law along n, F·n = K ξ − γ m_ij v_n (MODEL.md §3, F^r + F^d; positive
/// repulsive), with gm = γ m_ij and v_n = (v_i − v_j)·n. The floor is the same law
/// against a grain's mirror image, with the grain's mass for m_ij (MODEL.md §2).
template <class T>
SEDONSET_KERNEL T normal_force(const T& K, const T& xi, const T& gm, const T& vn) {
  return Sub(Mul(K, xi), Mul(gm, vn));
}

/// The contact force F = (F·n) n; kRelative (contact.damping = "relative") damps the
/// whole relative velocity, −γ m_ij Δv, i.e. also its tangential part Δv − v_n n.
template <int Dim, bool kRelative, class T>
SEDONSET_KERNEL void normal_force_vector(const T* n, const T* dv, const T& fn, const T& vn, const T& gm, T* F) {
  for (int c = 0; c < Dim; ++c) {
    F[c] = Mul(n[c], fn);
    if constexpr (kRelative) F[c] = Sub(F[c], Mul(Sub(dv[c], Mul(n[c], vn)), gm));
  }
}

/// K max(ξ, 0): the elastic part of the normal force, which caps Coulomb friction.
template <class T>
SEDONSET_KERNEL T elastic_force(const T& K, const T& xi, const Params<T>& p) {
  return Mul(K, IfThenElse(Lt(xi, p.zero), p.zero, xi));
}

/// k_t = K/(3 D_ij), Cundall–Strack's tangential stiffness.
template <class T>
SEDONSET_KERNEL T tangential_stiffness(const T& K, const T& inv_dij, const T& three) {
  return Div(Mul(K, inv_dij), three);
}

/// The contact point's slip velocity. It sits at arms a_i = R_i (1 − ξ), a_j = R_j (1 − ξ)
/// from the centres (the study's R_i to first order in ξ; a_i + a_j = r exactly, so the
/// pair's torques conserve angular momentum to round-off), so its relative velocity is
/// v_c = Δv − (a_i ω_i + a_j ω_j) × n, and v_t = v_c − (v_c·n) n. Returns the arms.
template <int Dim, class T>
SEDONSET_KERNEL void contact_slip(const T* dv, const T* n, const T* wi, const T* wj, const T& ri, const T& rj,
                                  const T& xi, const Params<T>& p, T* vt, T& ai, T& aj) {
  constexpr int S = Dim == 3 ? 3 : 1;
  const T omx = Sub(p.one, xi);
  ai = Mul(ri, omx), aj = Mul(rj, omx);
  T w[S], vc[Dim];
  for (int c = 0; c < S; ++c) w[c] = Add(Mul(wi[c], ai), Mul(wj[c], aj));
  if constexpr (Dim == 3) {  // w × n
    vc[0] = Sub(dv[0], Sub(Mul(w[1], n[2]), Mul(w[2], n[1])));
    vc[1] = Sub(dv[1], Sub(Mul(w[2], n[0]), Mul(w[0], n[2])));
    vc[2] = Sub(dv[2], Sub(Mul(w[0], n[1]), Mul(w[1], n[0])));
  } else {  // ω × r in the (x, z) plane: (−ω r_z, ω r_x)
    vc[0] = Sub(dv[0], Mul(Neg(w[0]), n[1]));
    vc[1] = Sub(dv[1], Mul(w[0], n[0]));
  }
  const T vcn = dot<Dim>(vc, n, p.zero);
  for (int c = 0; c < Dim; ++c) vt[c] = Sub(vc[c], Mul(n[c], vcn));
}

/// One step of Cundall–Strack's spring u_t (MODEL.md §3); F^t = −k_t u_t into Ft. u_t is
/// first turned into the current tangent plane (projected, then rescaled to keep its
/// length, so a rotating contact keeps its stored displacement; skipped when it turned by
/// under 10^-6 rad, where the length changed by under 10^-12), advanced by v_t dt, and
/// capped by Coulomb, |F^t| ≤ μ f_elastic: past the cap, rescaled to |F^t| = μ f_elastic
/// exactly (sliding).
template <int Dim, class T>
SEDONSET_KERNEL void tangential_spring(T* u, const T* n, const T* vt, const T& kt, const T& f_elastic,
                                       const Params<T>& p, T* Ft) {
  const T un = dot<Dim>(u, n, p.zero);
  const auto turned = Ne(un, p.zero);
  const T len2 = dot<Dim>(u, u, p.zero);
  const T t2 = Sub(len2, Mul(un, un));
  const auto restore = And(turned, Gt(Mul(un, un), Mul(p.tiny, len2)));
  const T scale = IfThenElse(Gt(t2, p.zero), Sqrt(Div(len2, t2)), p.zero);
  for (int c = 0; c < Dim; ++c) {
    T up = Sub(u[c], Mul(n[c], un));
    up = IfThenElse(restore, Mul(up, scale), up);
    u[c] = IfThenElse(turned, up, u[c]);
    u[c] = Add(u[c], Mul(vt[c], p.dt));
  }
  const T cap = Mul(p.mu, f_elastic);
  const T f2 = Mul(Mul(kt, kt), dot<Dim>(u, u, p.zero));
  const auto slide = Gt(f2, Mul(cap, cap));
  const T cut = Div(cap, Sqrt(f2));
  const T nkt = Neg(kt);
  for (int c = 0; c < Dim; ++c) {
    u[c] = IfThenElse(slide, Mul(u[c], cut), u[c]);
    Ft[c] = Mul(u[c], nkt);
  }
}

/// A Cundall–Strack contact whole: the normal force, the contact point's slip, the
/// spring's step and the torques. F (on i, normal + tangential), u_t updated, and the
/// torques (−a_i n) × F^t on i and (a_j n) × (−F^t) = −a_j n × F^t on j.
template <int Dim, class T>
SEDONSET_KERNEL void friction_contact(const T* d, const T& r2, const T* dv, const T* wi, const T* wj, const T& ri,
                                      const T& rj, const T& inv_dij, const T& m_ij, const Params<T>& p, T* u, T& xi,
                                      T* F, T* ti, T* tj) {
  constexpr int S = Dim == 3 ? 3 : 1;
  T n[Dim], vt[Dim], Ft[Dim], nxf[S], ai, aj;
  xi = overlap<Dim>(d, r2, inv_dij, p, n);
  const T vn = dot<Dim>(dv, n, p.zero);
  const T gm = Mul(p.gamma, m_ij);
  normal_force_vector<Dim, false>(n, dv, normal_force(p.K, xi, gm, vn), vn, gm, F);
  contact_slip<Dim>(dv, n, wi, wj, ri, rj, xi, p, vt, ai, aj);
  tangential_spring<Dim>(u, n, vt, tangential_stiffness(p.K, inv_dij, p.three), elastic_force(p.K, xi, p), p, Ft);
  for (int c = 0; c < Dim; ++c) F[c] = Add(F[c], Ft[c]);
  cross<Dim>(n, Ft, nxf);
  const T nai = Neg(ai), naj = Neg(aj);
  for (int c = 0; c < S; ++c) ti[c] = Mul(nxf[c], nai), tj[c] = Mul(nxf[c], naj);
}

/// A frictionless contact whole: F on i from the normal law (kRelative: the whole
/// relative velocity damped); returns ξ.
template <int Dim, bool kRelative, class T>
SEDONSET_KERNEL T normal_contact(const T* d, const T& r2, const T* dv, const T& inv_dij, const T& m_ij,
                                 const Params<T>& p, T* F) {
  T n[Dim];
  const T xi = overlap<Dim>(d, r2, inv_dij, p, n);
  const T vn = dot<Dim>(dv, n, p.zero);
  const T gm = Mul(p.gamma, m_ij);
  normal_force_vector<Dim, kRelative>(n, dv, normal_force(p.K, xi, gm, vn), vn, gm, F);
  return xi;
}
