// Working: a shape's intersection shown step by step, in the handout's names, for
// `rayterm explain`. Each shape fills its own beside its intersect(): the textbook's
// equation with its numbers, then every root with the reason it was kept or rejected.
//
// The record teaches; it never decides. The hit the product reports comes from intersect()
// (the caller keeps that); where intersect() takes a stable form (closest-approach shift,
// refinement), the textbook's root is listed here and the caller shows the product's root
// beside it, with their difference.
#pragma once

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "math/interval.h"

namespace rt {

struct WorkingTerm {
  std::string name;  // the handout's symbol, ASCII: "a", "b", "c", "discriminant", "N.V"
  double value = 0.0;
};

struct WorkingRoot {
  std::string name;  // "t1", "t2", "t (cap h = 0)", "t"
  double t = 0.0;
  bool accepted = false;
  std::string rejected_because;  // empty when accepted: "behind the eye", "outside 0 <= h <= H"
};

struct Working {
  std::string equation;  // "a t^2 + b t + c = 0, a = V.V, b = 2 f.V, c = f.f - r^2, f = O - C"
  std::vector<WorkingTerm> terms;
  std::vector<WorkingRoot> roots;
  std::string note;  // why there are no roots ("discriminant < 0: the ray misses"), or empty

  void term(std::string_view name, double value) { terms.push_back({std::string(name), value}); }
  void root(std::string_view name, double t, std::string_view rejected_because) {
    roots.push_back(
        {std::string(name), t, rejected_because.empty(), std::string(rejected_because)});
  }
  // A candidate root: rejected when outside `range` or for the shape's own reason (empty:
  // none); of the roots left the nearest is accepted, so a nearer one unseats a farther.
  void offer(std::string_view name, double t, Interval range, std::string_view shape_reason);
};

// The reason a root is outside [t_min, t_max] (empty when inside): t <= 0 is behind the
// eye; 0 < t < t_min is the self-hit guard of offset.h.
inline std::string_view range_reason(double t, double t_min, double t_max) {
  if (!(t > 0.0)) return "behind the eye (t <= 0)";
  if (t < t_min) return "below t_min (a self-hit at the origin)";
  if (t > t_max) return "farther than the range allows";
  return {};
}

inline void Working::offer(std::string_view name, double t, Interval range,
                           std::string_view shape_reason) {
  std::string_view why = range_reason(t, range.min, range.max);
  if (why.empty()) why = shape_reason;
  if (why.empty()) {
    for (WorkingRoot& r : roots) {
      if (!r.accepted) continue;
      if (r.t <= t) {
        why = "a nearer root was accepted";
        break;
      }
      r.accepted = false;
      r.rejected_because = "a nearer root was accepted";
    }
  }
  root(name, t, why);
}

// The schoolbook roots of a t^2 + b t + c = 0, as a reader recomputes them from the printed
// numbers: Δ = b^2 - 4ac formed plainly, t1 = (-b - sqrt Δ) / 2a, t2 = (-b + sqrt Δ) / 2a
// (t1 <= t2 when a > 0). With a = 0 the one root -c / b twice. `real` is false when Δ < 0.
struct TextbookRoots {
  double delta = 0.0;
  double t1 = 0.0;
  double t2 = 0.0;
  bool real = false;
};
inline TextbookRoots textbook_roots(double a, double b, double c) {
  TextbookRoots r;
  if (a == 0.0) {
    r.real = b != 0.0;
    r.t1 = r.t2 = -c / b;
    return r;
  }
  r.delta = b * b - 4.0 * a * c;
  r.real = r.delta >= 0.0;
  if (!r.real) return r;
  const double root = std::sqrt(r.delta);
  r.t1 = (-b - root) / (2.0 * a);
  r.t2 = (-b + root) / (2.0 * a);
  return r;
}

}  // namespace rt
