// The contact laws of MODEL.md §2–3, each written once as a stateless function of its
// inputs, generic over the number type T it runs on: double in the scalar passes, the
// floor and the asperity pass; a Highway vector of doubles in the vector passes
// (core/contact_simd_friction.cpp, contact_simd_normal.cpp), one pair per lane. Every pass thus evaluates the same
// expressions in the same order and gets the same bits by construction, as LAMMPS's
// GRANULAR kernel headers do for host and device code; ContactKernelBits confirms it.
//
// The arithmetic uses Highway's operation names (Add, Mul, IfThenElse, …). For a Highway
// vector the unqualified calls find Highway's own by argument-dependent lookup; for
// double they find the overloads below. A branch of the law is a selection, so a scalar
// pass computes both sides and keeps one: the value a branch would give. Every file is
// built with -ffp-contract=off, so no pass fuses a multiply and an add.
//
// The laws' bodies are in contact_kernels-inl.h, included here for double and in each
// Highway target's namespace for its vectors (contact_simd-inl.h), always inlined.
// Reduced units (MODEL.md §1).
#pragma once

#include <cmath>

namespace sedonset::kernel {

// Scalar lanes under Highway's names.
inline double Add(double a, double b) { return a + b; }
inline double Sub(double a, double b) { return a - b; }
inline double Mul(double a, double b) { return a * b; }
inline double Div(double a, double b) { return a / b; }
inline double Neg(double a) { return -a; }
inline double Sqrt(double a) { return std::sqrt(a); }
inline bool Lt(double a, double b) { return a < b; }
inline bool Gt(double a, double b) { return a > b; }
inline bool Ne(double a, double b) { return a != b; }
inline bool And(bool a, bool b) { return a && b; }
inline double IfThenElse(bool m, double yes, double no) { return m ? yes : no; }
inline double IfThenElseZero(bool m, double yes) { return m ? yes : 0.0; }

#define SEDONSET_KERNEL inline __attribute__((always_inline))
#include "core/contact_kernels-inl.h"

inline Params<double> scalar_params(double K, double gamma, double mu, double dt) {
  return {K, gamma, mu, dt, 0.0, 1.0, 3.0, 1e-12};
}

}  // namespace sedonset::kernel
