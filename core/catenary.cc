#include "core/catenary.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace icedem {
namespace {

std::string num(double v) {
  return message_number(v, 9);
}

// The profile equations and their Jacobian at (H, V).
struct Eval {
  double x, z;
  double dx_dh, dx_dv, dz_dh, dz_dv;
};

Eval evaluate(const CatenaryLine& l, double hz, double vt) {
  const double w = l.weight_n_m, len = l.length_m, ea = l.ea_n;
  const double p = vt / hz;
  const double pp = std::sqrt(1.0 + p * p);
  Eval e{};
  if (vt >= w * len) {  // fully suspended
    const double q = (vt - w * len) / hz;
    const double qq = std::sqrt(1.0 + q * q);
    // P - Q and 1/P - 1/Q in forms free of cancellation.
    const double p_minus_q = (p - q) * (p + q) / (pp + qq);
    const double inv_diff = -p_minus_q / (pp * qq);
    e.x = hz / w * (std::asinh(p) - std::asinh(q)) + hz * len / ea;
    e.z = hz / w * p_minus_q + (vt * len - 0.5 * w * len * len) / ea;
    e.dx_dh = (std::asinh(p) - std::asinh(q) - p / pp + q / qq) / w + len / ea;
    e.dx_dv = inv_diff / w;
    e.dz_dh = inv_diff / w;
    e.dz_dv = (p / pp - q / qq) / w + len / ea;
  } else {  // part of the line on the seabed
    const double grounded = len - vt / w;
    const double p_minus_1 = p * p / (pp + 1.0);  // P - 1
    const double inv_minus_1 = -p_minus_1 / pp;   // 1/P - 1
    e.x = grounded + hz / w * std::asinh(p) + hz * len / ea;
    e.z = hz / w * p_minus_1 + vt * vt / (2.0 * ea * w);
    e.dx_dh = (std::asinh(p) - p / pp) / w + len / ea;
    e.dx_dv = inv_minus_1 / w;
    e.dz_dh = inv_minus_1 / w;
    e.dz_dv = p / pp / w + vt / (ea * w);
    const double cb = l.seabed_friction;
    if (cb > 0.0) {
      const double g = grounded - hz / (cb * w);  // length of the grounded part with no tension
      if (g > 0.0) {
        e.x += cb * w / (2.0 * ea) * (g * g - grounded * grounded);
        e.dx_dh += -g / ea;
        e.dx_dv += hz / (w * ea);
      } else {
        e.x += -cb * w / (2.0 * ea) * grounded * grounded;
        e.dx_dv += cb * grounded / ea;
      }
    }
  }
  return e;
}

CatenaryState make_state(const CatenaryLine& l, double hz, double vt, double span, int iters) {
  const double wl = l.weight_n_m * l.length_m;
  CatenaryState s;
  s.span_m = span;
  s.horizontal_n = hz;
  s.vertical_n = vt;
  s.iterations = iters;
  if (vt < wl) {
    s.grounded_length_m = l.length_m - vt / l.weight_n_m;
    s.anchor_horizontal_n =
        std::max(hz - l.seabed_friction * l.weight_n_m * s.grounded_length_m, 0.0);
    s.anchor_vertical_n = 0.0;
  } else {
    s.grounded_length_m = 0.0;
    s.anchor_horizontal_n = hz;
    s.anchor_vertical_n = vt - wl;
  }
  return s;
}

double tolerance(const CatenaryLine& l, double span) {
  return 1e-11 * std::max(l.length_m, span);
}

}  // namespace

Status validate_catenary_line(const CatenaryLine& l) {
  const auto positive = [&](double v, FieldId field, const char* what) -> Status {
    if (!(v > 0.0) || !std::isfinite(v)) {
      return Status::InvalidArgument(
          std::string(what) + " must be a positive number; got " + num(v), field);
    }
    return Status::Ok();
  };
  if (Status s = positive(l.length_m, FieldId::kMooringCatenaryLengthM, "line length"); !s.ok()) {
    return s;
  }
  if (Status s = positive(l.ea_n, FieldId::kMooringCatenaryEaN, "axial rigidity EA"); !s.ok()) {
    return s;
  }
  if (Status s =
          positive(l.weight_n_m, FieldId::kMooringCatenaryWetWeightNM, "wet weight per length");
      !s.ok()) {
    return s;
  }
  if (Status s = positive(l.height_m, FieldId::kMooringCatenaryWaterDepthM,
                          "fairlead height above the seabed");
      !s.ok()) {
    return s;
  }
  if (!(l.length_m > l.height_m)) {
    return Status::InvalidArgument("line length " + num(l.length_m) +
                                       " m must exceed the fairlead height " + num(l.height_m) +
                                       " m above the seabed",
                                   FieldId::kMooringCatenaryLengthM);
  }
  if (!(l.seabed_friction >= 0.0) || !std::isfinite(l.seabed_friction)) {
    return Status::InvalidArgument("seabed friction must be >= 0; got " + num(l.seabed_friction),
                                   FieldId::kMooringCatenarySeabedFriction);
  }
  return Status::Ok();
}

double catenary_slack_span(const CatenaryLine& l) {
  // H -> 0: h = V/w + V^2 / (2 EA w), i.e. V^2 + 2 EA V - 2 EA w h = 0, and x = L - V/w.
  const double ea = l.ea_n, w = l.weight_n_m;
  const double v =
      2.0 * ea * w * l.height_m / (ea + std::sqrt(ea * ea + 2.0 * ea * w * l.height_m));
  return l.length_m - v / w;
}

Result<CatenaryState> catenary_at_tension(const CatenaryLine& l, double horizontal_n) {
  if (Status s = validate_catenary_line(l); !s.ok()) return s;
  const double hz = horizontal_n;
  if (!(hz > 0.0) || !std::isfinite(hz)) {
    return Status::InvalidArgument("horizontal tension must be positive; got " + num(hz));
  }
  const double h = l.height_m, wl = l.weight_n_m * l.length_m;
  // z(H, V) grows with V on both branches; bracket the root.
  double lo = 0.0, hi = wl;
  if (evaluate(l, hz, wl).z < h) {
    lo = wl;
    hi = 2.0 * wl;
    int grow = 0;
    while (evaluate(l, hz, hi).z < h) {
      lo = hi;
      hi *= 2.0;
      if (++grow > 200) return Status::OutOfRange("no vertical tension reaches the fairlead");
    }
  }
  double v = 0.5 * (lo + hi);
  int iters = 0;
  for (; iters < 200; ++iters) {
    const Eval e = evaluate(l, hz, v);
    const double r = e.z - h;
    if (std::abs(r) <= 1e-14 * std::max(l.length_m, h) * 16.0) break;
    (r < 0.0 ? lo : hi) = v;
    double next = v - r / e.dz_dv;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (hi - lo <= 4e-16 * hi || next == v) break;
    v = next;
  }
  const Eval e = evaluate(l, hz, v);
  return make_state(l, hz, v, e.x, iters);
}

Result<CatenaryState> solve_catenary(const CatenaryLine& l, double span_m) {
  if (Status s = validate_catenary_line(l); !s.ok()) return s;
  const double x = span_m, h = l.height_m, len = l.length_m, w = l.weight_n_m;
  if (!std::isfinite(x)) return Status::InvalidArgument("span must be finite");
  const double slack = catenary_slack_span(l);
  if (!(x > slack)) {
    return Status::OutOfRange("span " + num(x) + " m is at or below the slack limit " + num(slack) +
                              " m: the line carries no horizontal tension");
  }
  const double tol = tolerance(l, x);

  // Start of Peyrot & Goulois (1979), as in MAP++.
  const double lambda =
      (x * x + h * h >= len * len) ? 0.2 : std::sqrt(3.0 * ((len * len - h * h) / (x * x) - 1.0));
  double hz = std::max(std::abs(w * x / (2.0 * lambda)), 1e-6 * w * len);
  double vt = 0.5 * w * (h / std::tanh(lambda) + len);

  for (int it = 0; it < 100; ++it) {
    const Eval e = evaluate(l, hz, vt);
    const double rx = e.x - x, rz = e.z - h;
    if (std::abs(rx) <= tol && std::abs(rz) <= tol) return make_state(l, hz, vt, x, it);
    // The 2x2 Newton step by Cramer's rule. Eigen (Matrix2d::inverse, partialPivLu) was
    // measured in its place: 1.3% and 9.6% more instructions a solve, and H, V moved by
    // up to 2.5e-13 relative, which changes the moored runs' numbers (docs/architecture.md,
    // "Libraries").
    const double det = e.dx_dh * e.dz_dv - e.dx_dv * e.dz_dh;
    const double dh = (-rx * e.dz_dv + rz * e.dx_dv) / det;
    const double dv = (-rz * e.dx_dh + rx * e.dz_dh) / det;
    if (!std::isfinite(dh) || !std::isfinite(dv)) break;
    double t = 1.0;
    for (int k = 0; k < 60 && (hz + t * dh <= 0.0 || vt + t * dv <= 0.0); ++k) t *= 0.5;
    // Backtracking on the residual norm.
    const double r0 = std::hypot(rx, rz);
    for (int k = 0; k < 40; ++k) {
      const Eval n = evaluate(l, hz + t * dh, vt + t * dv);
      if (std::hypot(n.x - x, n.z - h) < (1.0 - 1e-4 * t) * r0) break;
      t *= 0.5;
    }
    const double hn = hz + t * dh, vn = vt + t * dv;
    if (!(hn > 0.0) || !(vn > 0.0) || (hn == hz && vn == vt)) break;
    hz = hn;
    vt = vn;
  }

  // Fallback: x(H) with V from the height equation is increasing in H; bisect on it.
  double lo = 0.0, hi = std::max(hz, w * x);
  int grow = 0;
  for (;;) {
    Result<CatenaryState> s = catenary_at_tension(l, hi);
    if (!s.ok()) return s.status();
    if (s->span_m >= x) break;
    lo = hi;
    hi *= 2.0;
    if (++grow > 200) return Status::OutOfRange("catenary solve failed at span " + num(x) + " m");
  }
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    Result<CatenaryState> s = catenary_at_tension(l, mid);
    if (!s.ok()) return s.status();
    if (std::abs(s->span_m - x) <= tol || hi - lo <= 4e-16 * hi) {
      s->iterations = 100 + it;
      s->span_m = x;
      return s;
    }
    (s->span_m < x ? lo : hi) = mid;
  }
  return Status::OutOfRange("catenary solve failed to converge at span " + num(x) + " m");
}

Result<CatenaryState> catenary_state(const CatenaryLine& l, double span_m) {
  if (Status s = validate_catenary_line(l); !s.ok()) return s;
  if (!std::isfinite(span_m)) return Status::InvalidArgument("span must be finite");
  const double slack = catenary_slack_span(l);
  if (span_m > slack) return solve_catenary(l, span_m);
  CatenaryState s;
  s.span_m = span_m;
  s.vertical_n = (l.length_m - slack) * l.weight_n_m;
  s.grounded_length_m = l.length_m - s.vertical_n / l.weight_n_m;
  return s;
}

Result<CatenaryCurve> catenary_curve(const CatenaryLine& l, double pretension_n,
                                     const CatenaryCurveOptions& o) {
  if (Status s = validate_catenary_line(l); !s.ok()) return s;
  if (!(pretension_n > 0.0) || !std::isfinite(pretension_n)) {
    return Status::InvalidArgument("pretension must be positive; got " + num(pretension_n),
                                   FieldId::kMooringCatenaryPretensionN);
  }
  if (!(o.step_m > 0.0) || !std::isfinite(o.step_m) || !(o.min_offset_m <= 0.0) ||
      !(o.max_offset_m >= 0.0) || !std::isfinite(o.min_offset_m) ||
      !std::isfinite(o.max_offset_m)) {
    return Status::InvalidArgument("curve offsets need min <= 0 <= max and a positive step");
  }
  const double kmin = std::ceil(o.min_offset_m / o.step_m - 1e-9);
  const double kmax = std::floor(o.max_offset_m / o.step_m + 1e-9);
  if (kmax - kmin > 100000.0) {
    return Status::InvalidArgument("a catenary curve of more than 100000 points was asked for");
  }
  Result<CatenaryState> zero = catenary_at_tension(l, pretension_n);
  if (!zero.ok()) return zero.status();
  const double wl = l.weight_n_m * l.length_m;
  if (!o.allow_anchor_uplift && zero->vertical_n > wl) {
    return Status::InvalidArgument(
        "a pretension of " + num(pretension_n) +
            " N lifts the whole line off the seabed (no catenary with seabed contact); lower "
            "it or allow anchor uplift",
        FieldId::kMooringCatenaryPretensionN);
  }
  CatenaryCurve out;
  out.span0_m = zero->span_m;
  const double slack = catenary_slack_span(l);
  const double slack_v = (l.length_m - slack) * l.weight_n_m;
  const auto k_begin = static_cast<long>(kmin), k_end = static_cast<long>(kmax);
  for (long k = k_begin; k <= k_end; ++k) {
    const double d = static_cast<double>(k) * o.step_m;
    const double span = out.span0_m + d;
    CatenaryState s;
    if (k == 0) {
      s = *zero;
    } else if (span <= slack) {
      s.span_m = span;
      s.vertical_n = slack_v;
      s.grounded_length_m = l.length_m - slack_v / l.weight_n_m;
    } else {
      Result<CatenaryState> r = solve_catenary(l, span);
      if (!r.ok()) {
        return Status(r.status().code(),
                      "catenary curve at offset " + num(d) + " m: " + r.status().message());
      }
      s = *r;
      if (k > 0 && !o.allow_anchor_uplift && s.vertical_n > wl) break;
    }
    out.curve.offset_m.push_back(d);
    out.curve.tension_n.push_back(s.horizontal_n);
    out.states.push_back(s);
  }
  if (Status s = out.curve.validate(); !s.ok()) {
    return Status::InvalidArgument("the catenary curve is unusable: " + s.message(),
                                   FieldId::kMooringCatenaryPretensionN);
  }
  return out;
}

Result<std::vector<MooringLine>> catenary_spread(int count, double fairlead_radius_m,
                                                 double first_heading_deg, const CatenaryLine& line,
                                                 double pretension_n,
                                                 const CatenaryCurveOptions& options,
                                                 FieldId fairlead_radius_field) {
  if (count < 1 || count > 1000) {
    return Status::InvalidArgument("line count must be in 1..1000; got " + std::to_string(count),
                                   FieldId::kMooringCatenaryCount);
  }
  if (!(fairlead_radius_m >= 0.0) || !std::isfinite(fairlead_radius_m)) {
    return Status::InvalidArgument("fairlead radius must be >= 0; got " + num(fairlead_radius_m),
                                   fairlead_radius_field);
  }
  if (!std::isfinite(first_heading_deg)) {
    return Status::InvalidArgument("first heading must be finite",
                                   FieldId::kMooringCatenaryFirstHeadingDeg);
  }
  if (Status s = validate_catenary_line(line); !s.ok()) return s;
  Result<CatenaryCurve> curve = catenary_curve(line, pretension_n, options);
  if (!curve.ok()) {
    // A curve that names no field of its own (a failed solve) is the spread's.
    return Status(curve.status().code(), curve.status().message(),
                  curve.status().field().empty() ? FieldRef(FieldId::kMooringCatenary)
                                                 : curve.status().field());
  }
  std::vector<MooringLine> lines;
  lines.reserve(static_cast<size_t>(count));
  for (int k = 0; k < count; ++k) {
    const double deg = first_heading_deg + 360.0 * k / count;
    const double a = deg * std::numbers::pi / 180.0;
    const Vec2 u{std::cos(a), std::sin(a)};
    lines.push_back(
        {fairlead_radius_m * u, (fairlead_radius_m + curve->span0_m) * u, curve->curve});
  }
  return lines;
}

}  // namespace icedem
