// FieldId and FieldRef: which scenario field an error is about, in core's own terms.
//
// core/ does not speak the API's dialect: a Status names the input it is about by a
// FieldRef (a FieldId and, for lists, the element's index and a sub-index), and api/
// maps it to the JSON Pointer of the request (api/field_paths.h, the one place that
// knows the JSON names). Each FieldId is one field of core/scenario.h that core itself
// validates; a new check on a new field adds a value here and its path there (the
// compiler refuses a mapping that misses one).
//
// Thread safety: plain values.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <limits>
#include <string>

namespace icedem {

// Every FieldId, in order, named once: the enum and field_id_name() are both drawn from
// this list, so that an enumerator cannot be added to one and forgotten in the other.
#define ICEDEM_FIELD_IDS(X)                                                       \
  X(kNone) /* the error is about no one field (a Status with no field) */         \
  X(kType)                                                                        \
  X(kDurationS)                                                                   \
  /* Scenario::ice */                                                             \
  X(kIceConcentration)                                                            \
  X(kIceMeanFloeSizeM)                                                            \
  X(kIceFieldLengthM)                                                             \
  X(kIceFieldWidthM)                                                              \
  X(kIceTessellations)                                                            \
  X(kIceFloesM) /* the list; index: the floe, sub-index: its vertex */            \
  /* Scenario::floater */                                                         \
  X(kFloaterDiameterM)                                                            \
  X(kFloaterPolygonM) /* the outline as a whole */                                \
  X(kFloaterMassKg)                                                               \
  X(kFloaterYawInertiaKgM2)                                                       \
  /* Scenario::mooring */                                                         \
  X(kMooringLines)         /* the list of explicit lines as a whole */            \
  X(kMooringLineFairleadM) /* index: the line */                                  \
  X(kMooringLineAnchorM)   /* index: the line */                                  \
  X(kMooringLineCurve)     /* index: the line (sub-index: the curve's point) */   \
  X(kMooringStiffnessScale)                                                       \
  X(kMooringDampingRatio)                                                         \
  X(kMooringKxNM)                                                                 \
  X(kMooringKyNM)                                                                 \
  X(kMooringKrotNmRad)                                                            \
  X(kMooringCatenary) /* the catenary spread as a whole */                        \
  X(kMooringCatenaryCount)                                                        \
  X(kMooringCatenaryWaterDepthM)                                                  \
  X(kMooringCatenaryLengthM)                                                      \
  X(kMooringCatenaryEaN)                                                          \
  X(kMooringCatenaryWetWeightNM)                                                  \
  X(kMooringCatenaryPretensionN)                                                  \
  X(kMooringCatenaryFirstHeadingDeg)                                              \
  X(kMooringCatenarySeabedFriction)                                               \
  /* Scenario::tow */                                                             \
  X(kTow)              /* the tow as a whole */                                   \
  X(kTowSpeedSchedule) /* index: the point, sub-index: 0 its time, 1 its speed */ \
  X(kTowBasinLengthM)                                                             \
  X(kTowBasinWidthM)                                                              \
  /* Scenario::numerics, Scenario::output */                                      \
  X(kNumericsTimeStepS)                                                           \
  X(kOutputIntervalS)

enum class FieldId {
#define ICEDEM_FIELD_ID_ENUMERATOR(name) name,
  ICEDEM_FIELD_IDS(ICEDEM_FIELD_ID_ENUMERATOR)
#undef ICEDEM_FIELD_ID_ENUMERATOR
};

// The enumerator's name ("kIceFloesM"), for diagnostics (Status::ToString); not a path.
const char* field_id_name(FieldId id);

// A field, and where in it for a list: FieldRef{FieldId::kIceFloesM, 3, 1} is vertex 1
// of floe 3. Converts from a FieldId, so that an error names a plain field as
// Status::InvalidArgument(message, FieldId::kIceConcentration).
struct FieldRef {
  static constexpr std::size_t kNoIndex = std::numeric_limits<std::size_t>::max();

  FieldRef() = default;
  // Implicit, so that a FieldId is a FieldRef (see above).
  FieldRef(FieldId f, std::size_t i = kNoIndex, std::size_t j = kNoIndex)  // NOLINT
      : field(f), index(i), sub_index(j) {}

  bool empty() const { return field == FieldId::kNone; }
  bool has_index() const { return index != kNoIndex; }
  bool has_sub_index() const { return sub_index != kNoIndex; }
  bool operator==(const FieldRef&) const = default;

  FieldId field = FieldId::kNone;
  std::size_t index = kNoIndex;
  std::size_t sub_index = kNoIndex;
};

// "kIceFloesM[3][1]", "kIceConcentration", "" for no field: diagnostics only.
std::string to_string(const FieldRef& f);
// For test failure messages (GoogleTest prints through it).
std::ostream& operator<<(std::ostream& os, const FieldRef& f);

}  // namespace icedem
