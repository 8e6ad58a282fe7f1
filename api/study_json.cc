#include "api/study_json.h"

#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "api/field_errors.h"
#include "api/preset_files.h"

namespace icedem::api {

namespace {

using json = nlohmann::json;

// Names and tags are labels for people and for URLs (?tag=): a control character
// (U+0000-U+001F, U+007F) is never meant, and PostgreSQL cannot store U+0000 in text,
// so both stores refuse the same inputs.
constexpr const char* kNoControlCharacters =
    "must not contain control characters (U+0000 to U+001F, U+007F)";
bool has_control_character(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u < 0x20 || u == 0x7f;
  });
}

// Errors of one study, each (path, message) once, capped like a scenario's.
class Errors {
 public:
  explicit Errors(std::vector<FieldError>* out) : list_(out, /*unique=*/true) {}
  void add(std::string path, std::string message) {
    list_.push_back({std::move(path), std::move(message)});
  }
  bool empty() const { return list_.empty(); }
  void close() { list_.close(); }

 private:
  FieldErrorList list_;
};

// Why `path` cannot be a varied field ("" when it can). The seed has its own key, and
// the type and preset decide what the other fields mean.
std::string pointer_fault(const std::string& path) {
  if (path.empty() || path[0] != '/')
    return "must be a JSON Pointer into the scenario, e.g. \"/ice/concentration\"";
  try {
    (void)json::json_pointer(path);
  } catch (const json::exception&) {
    return "is not a valid JSON Pointer (RFC 6901: \"~\" only as \"~0\" or \"~1\")";
  }
  if (path == "/seed") return "is varied by \"seeds\", not by an axis or a point";
  if (path == "/type" || path == "/preset") {
    return "cannot be varied: a study's jobs share the base's type and preset";
  }
  return "";
}

// Where a varied value sits in the request, to report its errors there.
struct Origin {
  std::string field;    // the pointer it sets
  std::string at;       // e.g. "/axes/1/values/2" or "/points/3/~1ice~1thickness_m"
  std::string path_at;  // where the pointer itself was given ("/axes/1/path"; for points = at)
};

// The study presets, as study requests without seeds: presets/studies/*.json,
// embedded at build time, each a study request with a "description" for the list.
const std::vector<std::pair<StudyPresetInfo, json>>& study_presets() {
  static const std::vector<std::pair<StudyPresetInfo, json>> kPresets = [] {
    std::vector<std::pair<StudyPresetInfo, json>> out;
    for (const EmbeddedFile& file : embedded_study_preset_files()) {
      json doc = json::parse(file.text);  // checked by the tests: every file parses
      std::string name(file.name.substr(0, file.name.size() - 5));  // less ".json"
      std::string description = doc.value("description", std::string());
      doc.erase("description");
      out.push_back({{std::move(name), std::move(description)}, std::move(doc)});
    }
    return out;
  }();
  return kPresets;
}

}  // namespace

const std::vector<StudyPresetInfo>& study_preset_list() {
  static const std::vector<StudyPresetInfo> kList = [] {
    std::vector<StudyPresetInfo> out;
    for (const auto& p : study_presets()) out.push_back(p.first);
    return out;
  }();
  return kList;
}

const nlohmann::json* find_study_preset(const std::string& name) {
  for (const auto& p : study_presets()) {
    if (p.first.name == name) return &p.second;
  }
  return nullptr;
}

ParsedStudy parse_study(const nlohmann::json& body) {
  ParsedStudy out;
  Errors errors(&out.errors);
  if (!body.is_object()) {
    errors.add("", "the study must be a JSON object");
    return out;
  }
  // A preset gives the request; the body's own keys replace its keys, and a body's
  // "base" is merged over the preset's base (objects field by field).
  json request = body;
  if (body.contains("preset")) {
    const json& p = body["preset"];
    const json* doc = p.is_string() ? find_study_preset(p.get<std::string>()) : nullptr;
    if (doc == nullptr) {
      std::string names;
      for (const auto& info : study_preset_list()) names += (names.empty() ? "" : ", ") + info.name;
      errors.add("/preset", "must name a study preset (" + names + ")");
      return out;
    }
    request = *doc;
    for (auto it = body.begin(); it != body.end(); ++it) {
      if (it.key() == "base" && it.value().is_object() && request.contains("base")) {
        request["base"].merge_patch(it.value());
      } else {
        request[it.key()] = it.value();
      }
    }
  }
  static const std::set<std::string> kKeys = {"name",   "tags",  "base",       "axes",  "combine",
                                              "points", "seeds", "exposure_s", "preset"};
  for (auto it = request.begin(); it != request.end(); ++it) {
    if (kKeys.count(it.key()) == 0) errors.add("/" + pointer_token(it.key()), "unknown field");
  }

  if (request.contains("name")) {
    const json& n = request["name"];
    if (!n.is_string()) {
      errors.add("/name", "must be a string");
    } else if (n.get_ref<const std::string&>().size() > study_limits::kMaxNameBytes) {
      errors.add("/name",
                 "must be at most " + std::to_string(study_limits::kMaxNameBytes) + " bytes");
    } else if (has_control_character(n.get_ref<const std::string&>())) {
      errors.add("/name", kNoControlCharacters);
    } else {
      out.name = n.get<std::string>();
    }
  }
  if (request.contains("tags")) {
    const json& t = request["tags"];
    if (!t.is_array() || t.size() > study_limits::kMaxTags) {
      errors.add("/tags", "must be an array of at most " + std::to_string(study_limits::kMaxTags) +
                              " strings");
    } else {
      std::set<std::string> seen;
      for (std::size_t k = 0; k < t.size(); ++k) {
        const std::string at = "/tags/" + std::to_string(k);
        if (!t[k].is_string() || t[k].get_ref<const std::string&>().empty() ||
            t[k].get_ref<const std::string&>().size() > study_limits::kMaxTagBytes) {
          errors.add(at, "must be a non-empty string of at most " +
                             std::to_string(study_limits::kMaxTagBytes) + " bytes");
        } else if (has_control_character(t[k].get_ref<const std::string&>())) {
          errors.add(at, kNoControlCharacters);
        } else if (!seen.insert(t[k].get<std::string>()).second) {
          errors.add(at, "repeats an earlier tag");
        } else {
          out.tags.push_back(t[k].get<std::string>());
        }
      }
    }
  }
  if (request.contains("exposure_s")) {
    const json& e = request["exposure_s"];
    if (!e.is_number() || !(e.get<double>() > 0.0) || e.get<double>() > 1e10) {
      errors.add("/exposure_s", "must be a number in (0, 1e10] (seconds)");
    } else {
      out.exposure_s = e.get<double>();
    }
  }
  const bool has_base = request.contains("base");
  if (!has_base) {
    errors.add("/base",
               "is required: the scenario request every job starts from, e.g. "
               "{\"type\": \"moored\"}");
  } else if (!request["base"].is_object()) {
    errors.add("/base", "must be a scenario request (a JSON object)");
  }

  // The points: each a list of (pointer, value) with where the user wrote it.
  std::vector<std::vector<std::pair<Origin, json>>> points;
  const bool has_axes = request.contains("axes"), has_points = request.contains("points");
  if (has_axes && has_points) errors.add("/points", "give axes or points, not both");
  if (request.contains("combine") && !has_axes) {
    errors.add("/combine", "applies only to axes");
  }
  std::string combine = "grid";
  if (request.contains("combine")) {
    const json& c = request["combine"];
    if (!c.is_string() || (c != "grid" && c != "zip")) {
      errors.add("/combine", "must be \"grid\" or \"zip\"");
    } else {
      combine = c.get<std::string>();
    }
  }
  if (has_axes && !has_points) {
    const json& axes = request["axes"];
    if (!axes.is_array() || axes.empty() || axes.size() > study_limits::kMaxAxes) {
      errors.add("/axes", "must be an array of 1 to " + std::to_string(study_limits::kMaxAxes) +
                              " axes, each {\"path\": pointer, \"values\": [...]}");
    } else {
      std::vector<std::string> paths(axes.size());
      std::vector<std::size_t> sizes(axes.size(), 0);
      bool good = true;
      for (std::size_t a = 0; a < axes.size(); ++a) {
        const std::string at = "/axes/" + std::to_string(a);
        const json& axis = axes[a];
        if (!axis.is_object()) {
          errors.add(at, "must be an object {\"path\": pointer, \"values\": [...]}");
          good = false;
          continue;
        }
        for (auto it = axis.begin(); it != axis.end(); ++it) {
          if (it.key() != "path" && it.key() != "values") {
            errors.add(at + "/" + pointer_token(it.key()), "unknown field");
          }
        }
        if (!axis.contains("path") || !axis["path"].is_string()) {
          errors.add(at + "/path", "is required: a JSON Pointer into the scenario");
          good = false;
        } else {
          paths[a] = axis["path"].get<std::string>();
          if (std::string fault = pointer_fault(paths[a]); !fault.empty()) {
            errors.add(at + "/path", fault);
            good = false;
          }
          for (std::size_t b = 0; b < a; ++b) {
            if (paths[b] == paths[a]) {
              errors.add(at + "/path", "repeats /axes/" + std::to_string(b) + "/path");
              good = false;
            }
          }
        }
        if (!axis.contains("values") || !axis["values"].is_array() || axis["values"].empty()) {
          errors.add(at + "/values", "is required: a non-empty array of the field's values");
          good = false;
        } else {
          sizes[a] = axis["values"].size();
        }
      }
      if (good && combine == "zip") {
        for (std::size_t a = 1; a < axes.size(); ++a) {
          if (sizes[a] != sizes[0]) {
            errors.add("/axes/" + std::to_string(a) + "/values",
                       "must have as many values as /axes/0/values (" + std::to_string(sizes[0]) +
                           ") to be zipped");
            good = false;
          }
        }
      }
      // Bound the product before building it (a grid of 8 axes of 1000 values).
      double count = combine == "zip" ? static_cast<double>(sizes[0]) : 1.0;
      if (combine == "grid") {
        for (std::size_t s : sizes) count *= static_cast<double>(s);
      }
      if (good && count > static_cast<double>(study_limits::kMaxJobs)) {
        errors.add("/axes", "make " + std::to_string(static_cast<long long>(count)) +
                                " points, more than the " + std::to_string(study_limits::kMaxJobs) +
                                " jobs a study may have");
        good = false;
      }
      if (good) {
        const auto n = static_cast<std::size_t>(count);
        for (std::size_t k = 0; k < n; ++k) {
          std::vector<std::pair<Origin, json>> p;
          // Grid: the last axis fastest (row-major), so the first axis is the slowest.
          std::size_t rest = k;
          std::vector<std::size_t> index(axes.size());
          for (std::size_t a = axes.size(); a-- > 0;) {
            if (combine == "zip") {
              index[a] = k;
            } else {
              index[a] = rest % sizes[a];
              rest /= sizes[a];
            }
          }
          for (std::size_t a = 0; a < axes.size(); ++a) {
            const std::string at = "/axes/" + std::to_string(a);
            p.push_back({{paths[a], at + "/values/" + std::to_string(index[a]), at + "/path"},
                         axes[a]["values"][index[a]]});
          }
          points.push_back(std::move(p));
        }
      }
    }
  } else if (has_points && !has_axes) {
    const json& pts = request["points"];
    if (!pts.is_array() || pts.empty() || pts.size() > study_limits::kMaxJobs) {
      errors.add("/points", "must be an array of 1 to " + std::to_string(study_limits::kMaxJobs) +
                                " points, each {pointer: value, ...}");
    } else {
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const std::string at = "/points/" + std::to_string(i);
        if (!pts[i].is_object() || pts[i].empty()) {
          errors.add(at, "must be a non-empty object {pointer: value, ...}");
          continue;
        }
        std::vector<std::pair<Origin, json>> p;
        for (auto it = pts[i].begin(); it != pts[i].end(); ++it) {
          const std::string here = at + "/" + pointer_token(it.key());
          if (std::string fault = pointer_fault(it.key()); !fault.empty()) {
            errors.add(here, "the key " + fault);
            continue;
          }
          p.push_back({{it.key(), here, here}, it.value()});
        }
        points.push_back(std::move(p));
      }
    }
  } else if (!has_axes && !has_points) {
    points.emplace_back();  // one point: the base itself
  }

  // Seeds: a count (1..n) or a list; absent, the base's own seed.
  bool seeds_given = false;
  if (request.contains("seeds")) {
    const json& s = request["seeds"];
    seeds_given = true;
    if (s.is_number_unsigned() || s.is_number_integer()) {
      if (s.is_number_integer() && s.get<std::int64_t>() < 1) {
        errors.add("/seeds", "must be a count of at least 1, or a list of seeds");
      } else if (s.get<std::uint64_t>() > study_limits::kMaxSeeds) {
        errors.add("/seeds", "must be at most " + std::to_string(study_limits::kMaxSeeds));
      } else {
        for (std::uint64_t k = 1; k <= s.get<std::uint64_t>(); ++k) out.seeds.push_back(k);
      }
    } else if (s.is_array() && !s.empty() && s.size() <= study_limits::kMaxSeeds) {
      std::set<std::uint64_t> seen;
      for (std::size_t k = 0; k < s.size(); ++k) {
        const std::string at = "/seeds/" + std::to_string(k);
        if (!s[k].is_number_unsigned() &&
            !(s[k].is_number_integer() && s[k].get<std::int64_t>() >= 0)) {
          errors.add(at, "must be a non-negative integer");
        } else if (!seen.insert(s[k].get<std::uint64_t>()).second) {
          errors.add(at, "repeats an earlier seed (it would give the same run)");
        } else {
          out.seeds.push_back(s[k].get<std::uint64_t>());
        }
      }
    } else {
      errors.add("/seeds", "must be a count (1 to " + std::to_string(study_limits::kMaxSeeds) +
                               ") or a list of 1 to " + std::to_string(study_limits::kMaxSeeds) +
                               " distinct seeds");
    }
  }
  if (!errors.empty()) {
    errors.close();
    return out;
  }
  const json& base = request["base"];
  if (!seeds_given) {
    // One run per point with the base's own seed (resolved below through its preset).
    ParsedScenario parsed = parse_scenario(base);
    out.seeds.push_back(parsed.ok() ? parsed.scenario.seed : 1);
  }
  const std::size_t job_count = points.size() * out.seeds.size();
  if (job_count > study_limits::kMaxJobs) {
    errors.add("/seeds", std::to_string(points.size()) + " points x " +
                             std::to_string(out.seeds.size()) + " seeds make " +
                             std::to_string(job_count) + " jobs, more than the " +
                             std::to_string(study_limits::kMaxJobs) + " a study may have");
    errors.close();
    return out;
  }
  const std::size_t base_bytes = base.dump().size();
  if (base_bytes * points.size() > study_limits::kMaxExpandedBytes) {
    errors.add("/base", "is " + std::to_string(base_bytes) + " bytes: swept over " +
                            std::to_string(points.size()) +
                            " points it is more than a study may expand to (" +
                            std::to_string(study_limits::kMaxExpandedBytes >> 20) + " MiB)");
    errors.close();
    return out;
  }

  // Each point once (the seed changes nothing else in a resolved scenario), each error
  // reported where its value was written.
  std::vector<json> resolved_points(points.size());
  std::vector<Scenario> scenarios(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    json job = base;
    bool set_ok = true;
    for (const auto& [origin, value] : points[i]) {
      try {
        job[json::json_pointer(origin.field)] = value;
      } catch (const json::exception&) {
        errors.add(origin.path_at, "cannot be set in the base: a part of " + origin.field +
                                       " there is not an object");
        set_ok = false;
      }
    }
    if (!set_ok) continue;
    job["seed"] = out.seeds.front();
    ParsedScenario parsed = parse_scenario(job);
    for (const FieldError& e : parsed.errors) {
      if (e.path == "/seed") {
        errors.add("/seeds", e.message);
        continue;
      }
      const Origin* hit = nullptr;
      for (const auto& [origin, value] : points[i]) {
        const std::string& f = origin.field;
        const bool under =
            e.path == f || (e.path.size() > f.size() && e.path.compare(0, f.size(), f) == 0 &&
                            e.path[f.size()] == '/');
        const bool over = f.size() > e.path.size() && f.compare(0, e.path.size(), e.path) == 0 &&
                          f[e.path.size()] == '/';
        if (under || (over && e.message == "unknown field")) hit = &origin;
      }
      if (hit == nullptr) {
        errors.add("/base" + e.path, e.message);
      } else if (e.message == "unknown field" || e.message.rfind("applies only to", 0) == 0) {
        errors.add(hit->path_at,
                   "names no field of this scenario (" + e.path + ": " + e.message + ")");
      } else {
        errors.add(hit->at + e.path.substr(std::min(e.path.size(), hit->field.size())), e.message);
      }
    }
    if (parsed.ok()) {
      resolved_points[i] = std::move(parsed.resolved);
      scenarios[i] = parsed.scenario;
    }
  }
  errors.close();
  if (!errors.empty()) return out;

  json fields = json::array(), point_docs = json::array();
  for (const auto& p : points) {
    json doc = json::object();
    for (const auto& [origin, value] : p) {
      doc[origin.field] = value;
      if (std::find(out.fields.begin(), out.fields.end(), origin.field) == out.fields.end()) {
        out.fields.push_back(origin.field);
      }
    }
    out.points.push_back(doc);
    point_docs.push_back(doc);
  }
  for (const std::string& f : out.fields) fields.push_back(f);
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::uint64_t seed : out.seeds) {
      json r = resolved_points[i];
      r["seed"] = seed;
      Scenario sc = scenarios[i];
      sc.seed = seed;
      out.jobs.push_back({i, seed, std::move(r), std::move(sc)});
    }
  }
  out.resolved = {{"name", out.name},
                  {"tags", out.tags},
                  {"base", base},
                  {"fields", fields},
                  {"points", point_docs},
                  {"seeds", out.seeds},
                  {"exposure_s", out.exposure_s}};
  if (body.contains("preset")) out.resolved["preset"] = body["preset"];
  if (has_axes) {
    out.resolved["axes"] = request["axes"];
    out.resolved["combine"] = combine;
  }
  return out;
}

ParsedStudy parse_study_body(std::string_view body) {
  // The byte-level checks are those of a scenario body (read_json_body).
  JsonBody bytes = read_json_body(body, "study");
  if (bytes.syntax_error) {
    ParsedStudy out;
    out.syntax_error = true;
    out.errors.push_back({"", std::move(bytes.message)});
    return out;
  }
  ParsedStudy out = parse_study(bytes.document);
  out.request = std::move(bytes.document);
  return out;
}

Problem study_problem(const ParsedStudy& parsed) {
  if (parsed.syntax_error) {
    return malformed_json(parsed.errors.empty() ? "malformed JSON" : parsed.errors[0].message);
  }
  const std::size_t n = parsed.errors.size();
  const std::string count =
      n > limits::kMaxReportedErrors
          ? "more than " + std::to_string(limits::kMaxReportedErrors) + " errors"
      : n == 1 ? "1 error"
               : std::to_string(n) + " errors";
  return Problem{
      422, "invalid-study", "Invalid study",
      "the study has " + count + ": " +
          (parsed.errors.empty() ? "" : parsed.errors[0].path + " " + parsed.errors[0].message) +
          (n > 1 ? ", ..." : ""),
      parsed.errors};
}

}  // namespace icedem::api
