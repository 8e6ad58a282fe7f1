// The JSON Pointers of the scenario fields core/ reports errors on: the one place that
// turns a core FieldRef (core/field_id.h) into the request's path.
//
// core/ names a bad input by a FieldId and, in a list, the element's index (and a
// sub-index); the API reports it at the JSON Pointer of the request body, e.g.
// FieldRef{FieldId::kIceFloesM, 3, 1} at "/ice/floes_m/3/1" and
// FieldRef{FieldId::kMooringLineCurve, 2} at "/mooring/lines/2/curve".
//
// Thread safety: pure functions.
#pragma once

#include <string>

#include "core/field_id.h"
#include "core/status.h"

namespace icedem::api {

// The JSON Pointer of `field`: the field's path, then for a list the index, the
// element's member when the id names one (a line's "curve") and the sub-index. "" for
// no field. An id of a list element given without an index gives the list's path.
std::string field_path(const FieldRef& field);

// "<JSON Pointer>: message", or the message alone when the status names no field: the
// words a failed run's problem and the logs give (api::from_status, server/).
std::string status_text(const Status& status);

}  // namespace icedem::api
