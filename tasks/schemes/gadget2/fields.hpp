#pragma once
// Gadget-2's particle fields beyond the core ones (particles/particles.hpp).
#include "tasks/particles/particles.hpp"

namespace sphtask::tasks::gadget2 {

struct Fields {
  // the entropy A = P / rho^gamma: full step (the IC's u until the first density pass converts
  // it), predicted for the force loop, and its rate
  Column A, A_pred, Adot;
  // force inputs: f P / rho^2, sound speed, viscosity coefficient alpha B, grad-h factor f
  Column pterm, c, visc, f;
  // optional: the Morris-Monaghan switch's alpha; conduction's predicted u and P
  Column alpha, u_pred, P;

  template <class Self, class Fn> static void visit(Self& p, Fn& fn) {
    const FieldVisitor<Self, Fn> f{fn};
    f.col("A", p.A);
    f.col("A_pred", p.A_pred);
    f.col("Adot", p.Adot);
    f.col("pterm", p.pterm);
    f.col("c", p.c);
    f.col("visc", p.visc);
    f.col("f", p.f);
    f.col("alpha", p.alpha, true);
    f.col("u_pred", p.u_pred, true);
    f.col("P", p.P, true);
  }
};

using Store = ParticleStore<Fields>;

}  // namespace sphtask::tasks::gadget2
