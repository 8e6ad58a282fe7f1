#include "core/field_id.h"

#include <ostream>

namespace icedem {

const char* field_id_name(FieldId id) {
  switch (id) {
    case FieldId::kNone:
      return "kNone";
    case FieldId::kType:
      return "kType";
    case FieldId::kDurationS:
      return "kDurationS";
    case FieldId::kIceConcentration:
      return "kIceConcentration";
    case FieldId::kIceMeanFloeSizeM:
      return "kIceMeanFloeSizeM";
    case FieldId::kIceFieldLengthM:
      return "kIceFieldLengthM";
    case FieldId::kIceFieldWidthM:
      return "kIceFieldWidthM";
    case FieldId::kIceTessellations:
      return "kIceTessellations";
    case FieldId::kIceFloesM:
      return "kIceFloesM";
    case FieldId::kFloaterDiameterM:
      return "kFloaterDiameterM";
    case FieldId::kFloaterPolygonM:
      return "kFloaterPolygonM";
    case FieldId::kFloaterMassKg:
      return "kFloaterMassKg";
    case FieldId::kFloaterYawInertiaKgM2:
      return "kFloaterYawInertiaKgM2";
    case FieldId::kMooringLines:
      return "kMooringLines";
    case FieldId::kMooringLineFairleadM:
      return "kMooringLineFairleadM";
    case FieldId::kMooringLineAnchorM:
      return "kMooringLineAnchorM";
    case FieldId::kMooringLineCurve:
      return "kMooringLineCurve";
    case FieldId::kMooringStiffnessScale:
      return "kMooringStiffnessScale";
    case FieldId::kMooringDampingRatio:
      return "kMooringDampingRatio";
    case FieldId::kMooringKxNM:
      return "kMooringKxNM";
    case FieldId::kMooringKyNM:
      return "kMooringKyNM";
    case FieldId::kMooringKrotNmRad:
      return "kMooringKrotNmRad";
    case FieldId::kMooringCatenary:
      return "kMooringCatenary";
    case FieldId::kMooringCatenaryCount:
      return "kMooringCatenaryCount";
    case FieldId::kMooringCatenaryWaterDepthM:
      return "kMooringCatenaryWaterDepthM";
    case FieldId::kMooringCatenaryLengthM:
      return "kMooringCatenaryLengthM";
    case FieldId::kMooringCatenaryEaN:
      return "kMooringCatenaryEaN";
    case FieldId::kMooringCatenaryWetWeightNM:
      return "kMooringCatenaryWetWeightNM";
    case FieldId::kMooringCatenaryPretensionN:
      return "kMooringCatenaryPretensionN";
    case FieldId::kMooringCatenaryFirstHeadingDeg:
      return "kMooringCatenaryFirstHeadingDeg";
    case FieldId::kMooringCatenarySeabedFriction:
      return "kMooringCatenarySeabedFriction";
    case FieldId::kTow:
      return "kTow";
    case FieldId::kTowSpeedSchedule:
      return "kTowSpeedSchedule";
    case FieldId::kTowBasinLengthM:
      return "kTowBasinLengthM";
    case FieldId::kTowBasinWidthM:
      return "kTowBasinWidthM";
    case FieldId::kNumericsTimeStepS:
      return "kNumericsTimeStepS";
    case FieldId::kOutputIntervalS:
      return "kOutputIntervalS";
  }
  return "kUnknown";
}

std::string to_string(const FieldRef& f) {
  if (f.empty()) return {};
  std::string out = field_id_name(f.field);
  // Appended piece by piece: GCC 12 at -O2 warns falsely of an overlap (-Wrestrict)
  // for "[" + std::string.
  if (f.has_index()) {
    out += '[';
    out += std::to_string(f.index);
    out += ']';
  }
  if (f.has_sub_index()) {
    out += '[';
    out += std::to_string(f.sub_index);
    out += ']';
  }
  return out;
}

std::ostream& operator<<(std::ostream& os, const FieldRef& f) {
  return os << (f.empty() ? "(no field)" : to_string(f));
}

}  // namespace icedem
