#include "api/field_paths.h"

namespace icedem::api {

namespace {

// Where a field is in the request: `path` for a plain field or a list, and for an id
// of a list element the member of the element it names (nullptr: the element itself).
struct Location {
  const char* path;
  const char* member = nullptr;
};

// No default: the compiler refuses a FieldId added to core without its path here.
Location location(FieldId id) {
  switch (id) {
    case FieldId::kNone:
      return {""};
    case FieldId::kType:
      return {"/type"};
    case FieldId::kDurationS:
      return {"/duration_s"};
    case FieldId::kIceConcentration:
      return {"/ice/concentration"};
    case FieldId::kIceMeanFloeSizeM:
      return {"/ice/mean_floe_size_m"};
    case FieldId::kIceFieldLengthM:
      return {"/ice/field_length_m"};
    case FieldId::kIceFieldWidthM:
      return {"/ice/field_width_m"};
    case FieldId::kIceTessellations:
      return {"/ice/tessellations"};
    case FieldId::kIceFloesM:
      return {"/ice/floes_m"};
    case FieldId::kFloaterDiameterM:
      return {"/floater/diameter_m"};
    case FieldId::kFloaterPolygonM:
      return {"/floater/polygon_m"};
    case FieldId::kFloaterMassKg:
      return {"/floater/mass_kg"};
    case FieldId::kFloaterYawInertiaKgM2:
      return {"/floater/yaw_inertia_kg_m2"};
    case FieldId::kMooringLines:
      return {"/mooring/lines"};
    case FieldId::kMooringLineFairleadM:
      return {"/mooring/lines", "fairlead_m"};
    case FieldId::kMooringLineAnchorM:
      return {"/mooring/lines", "anchor_m"};
    case FieldId::kMooringLineCurve:
      return {"/mooring/lines", "curve"};
    case FieldId::kMooringStiffnessScale:
      return {"/mooring/stiffness_scale"};
    case FieldId::kMooringDampingRatio:
      return {"/mooring/damping_ratio"};
    case FieldId::kMooringKxNM:
      return {"/mooring/kx_n_m"};
    case FieldId::kMooringKyNM:
      return {"/mooring/ky_n_m"};
    case FieldId::kMooringKrotNmRad:
      return {"/mooring/krot_nm_rad"};
    case FieldId::kMooringCatenary:
      return {"/mooring/catenary"};
    case FieldId::kMooringCatenaryCount:
      return {"/mooring/catenary/count"};
    case FieldId::kMooringCatenaryWaterDepthM:
      return {"/mooring/catenary/water_depth_m"};
    case FieldId::kMooringCatenaryLengthM:
      return {"/mooring/catenary/length_m"};
    case FieldId::kMooringCatenaryEaN:
      return {"/mooring/catenary/ea_n"};
    case FieldId::kMooringCatenaryWetWeightNM:
      return {"/mooring/catenary/wet_weight_n_m"};
    case FieldId::kMooringCatenaryPretensionN:
      return {"/mooring/catenary/pretension_n"};
    case FieldId::kMooringCatenaryFirstHeadingDeg:
      return {"/mooring/catenary/first_heading_deg"};
    case FieldId::kMooringCatenarySeabedFriction:
      return {"/mooring/catenary/seabed_friction"};
    case FieldId::kTow:
      return {"/tow"};
    case FieldId::kTowSpeedSchedule:
      return {"/tow/speed_schedule"};
    case FieldId::kTowBasinLengthM:
      return {"/tow/basin_length_m"};
    case FieldId::kTowBasinWidthM:
      return {"/tow/basin_width_m"};
    case FieldId::kNumericsTimeStepS:
      return {"/numerics/time_step_s"};
    case FieldId::kOutputIntervalS:
      return {"/output/interval_s"};
  }
  return {""};
}

}  // namespace

std::string field_path(const FieldRef& field) {
  const Location at = location(field.field);
  std::string path = at.path;
  if (!field.has_index()) return path;
  path += '/';  // (not "/" + ...: GCC 12 at -O2 warns falsely of an overlap there)
  path += std::to_string(field.index);
  if (at.member != nullptr) path += std::string("/") + at.member;
  if (field.has_sub_index()) {
    path += '/';
    path += std::to_string(field.sub_index);
  }
  return path;
}

std::string status_text(const Status& status) {
  if (status.field().empty()) return status.message();
  return field_path(status.field()) + ": " + status.message();
}

}  // namespace icedem::api
