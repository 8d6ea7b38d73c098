#pragma once
// The particle store: structure of arrays, one contiguous array per field component.
//
// Fields come in two lists: the core fields every scheme's particles carry (what the generic
// machinery reads: drift, kick, sort, the h iteration, the time bins, the watchdog), and the
// scheme's own (schemes/<name>/fields.hpp). ParticleStore<SchemeFields> is both; its
// for_each_field() visits both lists, and resizing, the permutation after a sort, checkpoints,
// the API's field views and the tests all iterate over it. A field belongs to exactly one list.
//
// Full-step state (x, v, the scheme's thermal variable) is kept apart from the predicted state
// the force loop reads (v_pred and the scheme's predicted thermal state), so a block can be
// kicked while its neighbours' force tasks still read it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

namespace sphtask::tasks {

using Column = std::vector<double>;
using Vector3 = std::array<Column, 3>;

struct FieldInfo {
  std::string_view name;
  int ncomp;
  bool optional = false;  // allocated only when the scheme's options use it (empty otherwise)
};

// Calls fn(info, columns) for one field; the helpers every field list is written with.
template <class Self, class Fn> struct FieldVisitor {
  using Col = std::conditional_t<std::is_const_v<Self>, const Column, Column>;
  Fn& fn;
  template <class V> void vec(std::string_view name, V& c) const {
    Col* cols[3] = {&c[0], &c[1], &c[2]};
    fn(FieldInfo{name, 3}, std::span<Col* const>(cols, 3));
  }
  void col(std::string_view name, Col& c, bool optional = false) const {
    Col* cols[1] = {&c};
    fn(FieldInfo{name, 1, optional}, std::span<Col* const>(cols, 1));
  }
};

struct CoreFields {
  // full step
  Vector3 x, v;
  Column m;
  std::vector<std::int64_t> id;
  // predicted for the force loop
  Vector3 v_pred;
  Column h;
  // the density sums (physics/density.hpp), which the h iteration and the prediction of inactive
  // particles read
  Column rho, rho_dh, wcount, div_v;
  // force outputs
  Vector3 a;
  Column v_sig;
  // Two density sums that only the ghost reads, the velocity curl and d wcount / dh, are kept in
  // the columns of a and v_sig (SWIFT's density/force union, hydro_part.h): from a particle's drift,
  // whose prediction of v~ is the last read of a, to its ghost, which clears a and sets v_sig,
  // neither holds anything. Inactive particles, whose a and v_sig stay, get no density sums.
  Vector3& curl_v() { return a; }
  const Vector3& curl_v() const { return a; }
  Column& wcount_dh() { return v_sig; }
  const Column& wcount_dh() const { return v_sig; }
  // time bins: the tick at which the particle's current step began, the step's length 2^bin
  // ticks, the smallest bin among its neighbours, the smallest bin of an active neighbour that
  // wants it woken (plus one; 0: none), and whether it is updated in this fire; a step a wake-up
  // shortened ends at ti_end_woken instead of ti_begin + 2^bin (0: not woken)
  std::vector<std::int64_t> ti_begin, ti_end_woken;
  std::vector<std::int8_t> bin, min_ngb_bin, wake;
  std::vector<std::uint8_t> active;

  template <class Self, class Fn> static void visit(Self& p, Fn& fn) {
    const FieldVisitor<Self, Fn> f{fn};
    f.vec("x", p.x);
    f.vec("v", p.v);
    f.col("m", p.m);
    f.vec("v_pred", p.v_pred);
    f.col("h", p.h);
    f.col("rho", p.rho);
    f.col("rho_dh", p.rho_dh);
    f.col("wcount", p.wcount);
    f.col("div_v", p.div_v);
    f.vec("a", p.a);
    f.col("v_sig", p.v_sig);
  }

  template <class Self, class Fn> static void visit_integers(Self& p, Fn& fn) {
    fn("id", p.id);
    fn("ti_begin", p.ti_begin);
    fn("ti_end_woken", p.ti_end_woken);
    fn("bin", p.bin);
    fn("min_ngb_bin", p.min_ngb_bin);
    fn("active", p.active);
    fn("wake", p.wake);
  }
};

// The core fields and a scheme's: SchemeFields provides visit(self, fn) like CoreFields.
template <class SchemeFields> struct ParticleStore : CoreFields, SchemeFields {
  std::size_t size() const { return m.size(); }

  // Calls fn(info, columns) for every double field, columns being its component arrays.
  template <class Fn> void for_each_field(Fn&& fn) { visit_all(*this, fn); }
  template <class Fn> void for_each_field(Fn&& fn) const { visit_all(*this, fn); }
  // Calls fn(name, column) for every integer field (id and the time-bin fields).
  template <class Fn> void for_each_integer_field(Fn&& fn) { CoreFields::visit_integers(*this, fn); }
  template <class Fn> void for_each_integer_field(Fn&& fn) const { CoreFields::visit_integers(*this, fn); }

  // Every field but the optional ones resized to n (new entries zero).
  void resize(std::size_t n) {
    for_each_field([n](const FieldInfo& info, std::span<Column* const> cols) {
      for (Column* c : cols) info.optional ? c->clear() : c->assign(n, 0.0);
    });
    for_each_integer_field([n](std::string_view, auto& col) { col.assign(n, 0); });
  }

  // Every non-optional field not already of size n made n zeros (fields moved in are kept).
  void allocate_missing(std::size_t n) {
    for_each_field([n](const FieldInfo& info, std::span<Column* const> cols) {
      for (Column* c : cols)
        if (!info.optional && c->size() != n) c->assign(n, 0.0);
    });
    for_each_integer_field([n](std::string_view, auto& col) {
      if (col.size() != n) col.assign(n, 0);
    });
  }

  // An optional field sized like the others, filled with value.
  void allocate_optional(std::string_view name, double value = 0) {
    for_each_field([&](const FieldInfo& info, std::span<Column* const> cols) {
      if (info.optional && info.name == name) cols[0]->assign(size(), value);
    });
  }

  // Reorders every field so that new position k holds old position order[k]. Serial: a few ms
  // per 10^5 particles, only on the steps that re-sort.
  void permute(std::span<const std::uint32_t> order) {
    Column scratch;
    for (Column* c : columns()) gather(*c, order, scratch);
    permute_integers(order);
  }

  // The allocated double columns (each component of a vector field), for work spread over them.
  std::vector<Column*> columns() {
    std::vector<Column*> out;
    for_each_field([&](const FieldInfo&, std::span<Column* const> cols) {
      for (Column* c : cols)
        if (!c->empty()) out.push_back(c);
    });
    return out;
  }

  // The integer columns (serial: a few small columns).
  void permute_integers(std::span<const std::uint32_t> order) {
    for_each_integer_field([&](std::string_view, auto& col) {
      std::remove_reference_t<decltype(col)> scratch_int;
      gather(col, order, scratch_int);
    });
  }

  // Bytes held by the field arrays, for the memory report.
  std::size_t bytes() const {
    std::size_t b = 0;
    for_each_integer_field([&](std::string_view, const auto& col) { b += col.capacity() * sizeof(col[0]); });
    for_each_field([&](const FieldInfo&, std::span<const Column* const> cols) {
      for (const Column* c : cols) b += c->capacity() * sizeof(double);
    });
    return b;
  }

 private:
  template <class Self, class Fn> static void visit_all(Self& p, Fn& fn) {
    CoreFields::visit(static_cast<std::conditional_t<std::is_const_v<Self>, const CoreFields, CoreFields>&>(p), fn);
    SchemeFields::visit(static_cast<std::conditional_t<std::is_const_v<Self>, const SchemeFields, SchemeFields>&>(p),
                        fn);
  }

  template <class T> static void gather(std::vector<T>& col, std::span<const std::uint32_t> order, std::vector<T>& scratch) {
    if (col.empty()) return;  // an optional field this run does not use
    scratch.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = col[order[k]];
    col.swap(scratch);
  }
};

}  // namespace sphtask::tasks
