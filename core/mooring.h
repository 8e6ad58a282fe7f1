// Moored floater (docs/model.md §5.1, Eqs. 8-9): horizontal mooring lines with tabulated
// tension-offset curves, plus the linear mooring damping of Eq. 9.
//
// Each line joins a fairlead on the floater (body frame, relative to the floater's
// centroid) to an anchor fixed in the world. Its offset d is the change of the
// horizontal fairlead-to-anchor distance from its value at the reference pose (the
// floater's centroid at `reference_position_m`, yaw 0); d > 0 means stretched. The
// line's horizontal tension T(d) (T(0) is the pretension) pulls the fairlead toward
// the anchor:
//
//     F = sum_i T_i u_i,    M = sum_i r_i x T_i u_i                       (Eq. 8)
//
// with u_i the unit vector fairlead -> anchor and r_i the fairlead relative to the
// centroid in the world frame at the current yaw. Damping (Eq. 9):
//
//     F_x = -2 zeta sqrt(K_x m) v_x,  F_y = -2 zeta sqrt(K_y m) v_y,
//     M   = -2 zeta sqrt(K_rot J) w.
//
// Stiffness scale s (the paper's "5% of default" case is s = 0.05): every curve is
// used as T_s(d) = T(s d). The pretension T(0) is kept and every slope is multiplied by
// s; the range of offsets a curve covers grows by 1/s. docs/mooring.md explains why.
//
// The "fixed" mode of the scenario (floater held still) is not this class's business.
//
// Thread safety: evaluate() records the last per-line tensions and any out-of-range
// offsets (for output and error reporting); use one Mooring per World, from the
// World's thread. restoring(), stiffness() and the other const members are pure.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/status.h"
#include "core/vec2.h"
#include "core/world.h"

namespace icedem {

// What a curve does at offsets outside its tabulated range.
enum class OutOfRangePolicy {
  kError,        // a run error: the Mooring records it (range_error()); the tension is
                 // held at the end value so that the step stays finite
  kExtrapolate,  // linear extrapolation from the end segment (never below 0 N)
};

// A tabulated tension-offset curve T(d), linearly interpolated.
struct TensionCurve {
  std::vector<double> offset_m;   // d, m, strictly increasing, finite; must include 0
                                  // within its range (the reference pose)
  std::vector<double> tension_n;  // T(d), N, >= 0 (a line cannot push), non-decreasing,
                                  // finite; as many values as offsets, at least 2

  // OK when the rules in the comments above hold. Errors are InvalidArgument naming
  // `field` (e.g. FieldRef{FieldId::kMooringLineCurve, 3}) and, in the message, the
  // offending point.
  Status validate(FieldRef field = {}) const;

  // REQUIRES (all below): validate() is OK.
  double min_offset() const { return offset_m.front(); }
  double max_offset() const { return offset_m.back(); }
  bool covers(double d) const { return d >= offset_m.front() && d <= offset_m.back(); }
  // T(d): linear interpolation inside the range; outside it the end value (kError) or
  // the linear extension of the end segment clamped at 0 N (kExtrapolate).
  double tension(double d, OutOfRangePolicy policy) const;
};

// Line of a moored floater.
struct MooringLine {
  Vec2 fairlead_m;     // body frame, relative to the floater's centroid, m
  Vec2 anchor_m;       // world frame, m
  TensionCurve curve;  // horizontal tension against offset (unscaled)
};

// Stiffness of the mooring at the reference pose.
struct MooringStiffness {
  double kx_n_m = 0.0;       // K_x = -dF_x/dx, N/m
  double ky_n_m = 0.0;       // K_y = -dF_y/dy, N/m
  double krot_nm_rad = 0.0;  // K_rot = -dM/dyaw, N m/rad
};

struct MooringParams {
  std::vector<MooringLine> lines;       // at least one
  Vec2 reference_position_m{0.0, 0.0};  // floater centroid at which every offset is 0, m
  double stiffness_scale = 1.0;         // s, > 0: curves are used as T(s d) (0.05 = the paper's 5%)
  double damping_ratio = 0.04;          // zeta_moor of Eq. 9, [0, 1)
  double mass_kg = 2.8e7;               // floater mass m of Eq. 9, kg, > 0
  double yaw_inertia_kg_m2 = 1.64e9;    // floater yaw inertia J of Eq. 9, kg m^2, > 0
  // Stiffnesses for the damping of Eq. 9 (and natural_period_s), each >= 0. When
  // absent, derived from the lines (line_stiffness()), stiffness scale included.
  std::optional<double> kx_n_m, ky_n_m, krot_nm_rad;
  OutOfRangePolicy out_of_range = OutOfRangePolicy::kError;
};

// The first offset that left a curve's range (policy kError).
struct RangeViolation {
  int line = 0;           // index into MooringParams::lines
  double offset_m = 0.0;  // the offending offset d
  double min_m = 0.0;     // the range of d the scaled curve covers: [min, max] / s
  double max_m = 0.0;
  double time_s = 0.0;  // time passed to evaluate()
};

// Step of the central differences that derive the stiffnesses from the lines.
inline constexpr double kMooringStiffnessStepM = 0.01;      // translation, m
inline constexpr double kMooringStiffnessStepRad = 1.0e-4;  // yaw, rad

// Where a mooring's lines come from: it decides the field an error about a line names.
enum class MooringLineSource {
  kExplicit,  // Scenario::mooring.lines, in order: line i is FieldRef{kMooringLine*, i}
  // A catenary spread (catenary_spread() of Scenario::mooring.catenary): the scenario has
  // no line of its own to point at, so an error about any line names kMooringCatenary.
  kCatenarySpread,
};

class Mooring : public ExternalLoad {
 public:
  // Validates `params`; errors name the scenario field at fault
  // (FieldRef{kMooringLineCurve, 3}, kMooringStiffnessScale, kFloaterMassKg, ...), a
  // line's as `source` says.
  static Result<Mooring> Create(MooringParams params,
                                MooringLineSource source = MooringLineSource::kExplicit);

  // Restoring wrench (Eq. 8) plus damping (Eq. 9) at the given predicted state.
  // Records the per-line tensions and, under kError, out-of-range offsets.
  Wrench evaluate(double time_s, const Pose& pose, const Twist& twist) override;

  // Eq. 8 alone (no damping, nothing recorded). Out-of-range offsets follow the
  // policy (end value under kError).
  Wrench restoring(const Pose& pose) const;
  // Eq. 9 alone.
  Wrench damping(const Twist& twist) const;
  // Per line at `pose`, as evaluate() records them but pure: the horizontal tension of
  // the scaled curve (N, out-of-range offsets following the policy) and the offset d
  // (m). REQUIRES: both spans have one element per line.
  void line_state(const Pose& pose, std::span<double> tension_n, std::span<double> offset_m) const;

  // Stiffnesses used by the damping: user-given where given, else line_stiffness().
  const MooringStiffness& stiffness() const { return stiffness_; }
  // Stiffnesses the lines themselves give at the reference pose (central differences
  // of restoring() with steps kMooringStiffnessStep*, curves extended linearly past their
  // ends for this derivation only), stiffness scale included.
  const MooringStiffness& line_stiffness() const { return line_stiffness_; }
  // 2 pi sqrt(m / K_x) with K_x = stiffness().kx_n_m; +infinity when K_x <= 0.
  double natural_period_s(double mass_kg) const;

  // Per line at the last evaluate(): horizontal tension (N, scaled curve) and offset (m).
  // Zero before the first evaluate().
  std::span<const double> tensions_n() const { return tension_; }
  std::span<const double> offsets_m() const { return offset_; }

  // Out-of-range bookkeeping (policy kError; always empty under kExtrapolate).
  // Number of (evaluate call, line) pairs whose offset left the curve's range.
  int64_t range_violations() const { return violations_; }
  const std::optional<RangeViolation>& first_range_violation() const { return first_; }
  // A message for the job's failure: which line, the offset, the range, when, and how
  // many evaluations were out of range. Empty when none.
  std::optional<std::string> range_error() const;
  // The same as an OutOfRange Status naming line i's curve (kMooringLineCurve, or
  // kMooringCatenary for a spread); OK when none.
  Status range_status() const;
  void clear_range_violations();

  const MooringParams& params() const { return params_; }

 private:
  Mooring() = default;
  // Eq. 8 at `pose`; fills per-line tensions/offsets when the spans are non-empty.
  Wrench restoring_impl(const Pose& pose, OutOfRangePolicy policy, std::span<double> tension,
                        std::span<double> offset) const;

  // The field an error about line `i`'s `member` (kMooringLine*) names, as source_ says.
  FieldRef line_field(FieldId member, std::size_t i) const;

  MooringParams params_;
  MooringLineSource source_ = MooringLineSource::kExplicit;
  std::vector<double> reference_distance_;
  MooringStiffness line_stiffness_, stiffness_;
  // Eq. 9 coefficients: 2 zeta sqrt(K m), N s/m, and 2 zeta sqrt(K_rot J), N m s/rad;
  // a negative K (a layout that destabilises the floater, docs/mooring.md) gives no
  // damping in that direction.
  double cx_ = 0.0, cy_ = 0.0, crot_ = 0.0;
  std::vector<double> tension_, offset_;
  int64_t violations_ = 0;
  std::optional<RangeViolation> first_;
};

}  // namespace icedem
