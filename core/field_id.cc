#include "core/field_id.h"

#include <ostream>

namespace icedem {

const char* field_id_name(FieldId id) {
  switch (id) {
#define ICEDEM_FIELD_ID_CASE(name) \
  case FieldId::name:              \
    return #name;
    ICEDEM_FIELD_IDS(ICEDEM_FIELD_ID_CASE)
#undef ICEDEM_FIELD_ID_CASE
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
