#pragma once
// The particle store: structure of arrays, one contiguous array per field component.
// Full-step state (x, v, A, m, id) is kept apart from the predicted state the force loop reads
// (v_pred, A_pred), so a block can be kicked while its neighbours' force tasks still read it.
// for_each_field() is the one list of fields: resizing, the permutation after a sort, and the
// tests iterate over it, so a new field is added in exactly one place.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

namespace sphtask::tasks {

enum class FieldGroup { state, predicted, density, force };

struct FieldInfo {
  std::string_view name;
  FieldGroup group;
  int ncomp;
  bool optional = false;  // allocated only by the schemes that use it (empty otherwise)
};

struct Particles {
  using Column = std::vector<double>;
  using Vector3 = std::array<Column, 3>;

  // full step
  Vector3 x, v;
  Column m, A;  // A holds the internal energy u until the first density pass converts it
  std::vector<std::int64_t> id;
  // predicted for the force loop
  Vector3 v_pred;
  Column A_pred, h;
  // density outputs
  Column rho, rho_dh, wcount, wcount_dh, div_v;
  Vector3 curl_v;
  // force inputs and outputs
  Column pterm, c, visc, f;  // f P / rho^2, sound speed, viscosity coefficient alpha B, grad-h f
  Vector3 a;
  Column Adot, v_sig;
  // optional: the viscosity switch's alpha; conduction's predicted u and P
  Column alpha, u_pred, P;
  // time bins: the tick at which the particle's current step began, the step's length
  // 2^bin ticks, the smallest bin among its neighbours (for the limiter), and this fire's flags
  std::vector<std::int64_t> ti_begin;
  std::vector<std::int8_t> bin, min_ngb_bin;
  std::vector<std::uint8_t> active, wake;

  std::size_t size() const { return m.size(); }

  // Calls fn(info, columns) for every double field, columns being its component arrays.
  template <class Fn> void for_each_field(Fn&& fn) { visit_fields(*this, fn); }
  template <class Fn> void for_each_field(Fn&& fn) const { visit_fields(*this, fn); }
  // Calls fn(name, column) for every integer field (id and the time-bin fields).
  template <class Fn> void for_each_integer_field(Fn&& fn) { visit_integer_fields(*this, fn); }
  template <class Fn> void for_each_integer_field(Fn&& fn) const { visit_integer_fields(*this, fn); }

  // Every field but the optional ones resized to n (new entries zero).
  void resize(std::size_t n);
  // Every non-optional field not already of size n made n zeros (fields moved in are kept).
  void allocate_missing(std::size_t n);
  // An optional field (alpha, u_pred, P) sized like the others, filled with value.
  void allocate_optional(std::string_view name, double value = 0);

  // Reorders every field (and id) so that new position k holds old position order[k].
  void permute(std::span<const std::uint32_t> order);

  // Bytes held by the field arrays, for the memory report.
  std::size_t bytes() const;

 private:
  template <class Self, class Fn> static void visit_integer_fields(Self& p, Fn& fn) {
    fn("id", p.id);
    fn("ti_begin", p.ti_begin);
    fn("bin", p.bin);
    fn("min_ngb_bin", p.min_ngb_bin);
    fn("active", p.active);
    fn("wake", p.wake);
  }

  template <class Self, class Fn> static void visit_fields(Self& p, Fn& fn) {
    using Col = std::conditional_t<std::is_const_v<Self>, const Column, Column>;
    auto vec = [&](std::string_view name, FieldGroup g, auto& c) {
      Col* cols[3] = {&c[0], &c[1], &c[2]};
      fn(FieldInfo{name, g, 3}, std::span<Col* const>(cols, 3));
    };
    auto col = [&](std::string_view name, FieldGroup g, Col& c, bool optional = false) {
      Col* cols[1] = {&c};
      fn(FieldInfo{name, g, 1, optional}, std::span<Col* const>(cols, 1));
    };
    using enum FieldGroup;
    vec("x", state, p.x);
    vec("v", state, p.v);
    col("m", state, p.m);
    col("A", state, p.A);
    vec("v_pred", predicted, p.v_pred);
    col("A_pred", predicted, p.A_pred);
    col("h", predicted, p.h);
    col("rho", density, p.rho);
    col("rho_dh", density, p.rho_dh);
    col("wcount", density, p.wcount);
    col("wcount_dh", density, p.wcount_dh);
    col("div_v", density, p.div_v);
    vec("curl_v", density, p.curl_v);
    col("pterm", force, p.pterm);
    col("c", force, p.c);
    col("visc", force, p.visc);
    col("f", force, p.f);
    vec("a", force, p.a);
    col("Adot", force, p.Adot);
    col("v_sig", force, p.v_sig);
    col("alpha", state, p.alpha, true);
    col("u_pred", predicted, p.u_pred, true);
    col("P", force, p.P, true);
  }
};

}  // namespace sphtask::tasks
