#pragma once
// Case files: TOML in SI units (angles in degrees, named *_deg). Every key is declared once in a
// schema (case_schema()) with its type, range, default and meaning; parsing, validation, the
// docs/user-guide.md's key tables and `gwflow keys` all read that one schema.
#include <stdexcept>
#include <string>
#include <vector>

#include "gwflow/continuum/model/scene.hpp"
#include "gwflow/io/schema.hpp"

namespace gwflow {

const std::vector<KeySpec>& case_schema();


// Parse a case file; each override is "dotted.key=value" (value in TOML syntax, or bare text).
Scene load_case(const std::string& path, const std::vector<std::string>& overrides = {});
Scene parse_case(const std::string& toml_text, const std::string& source_name,
                 const std::vector<std::string>& overrides = {});

// A case file read and parsed once, with its overrides applied: scene() is its Scene, and with()
// the Scene under further overrides, validated like parse_case but without reading or parsing the
// text again — a continuation's every member, a transient run's mid-run changes.
class CaseDocument {
 public:
  // Reads `path`; throws CaseError naming the file, the key or the override at fault.
  static CaseDocument read(const std::string& path, const std::vector<std::string>& overrides = {});
  static CaseDocument parse(const std::string& toml_text, const std::string& source_name,
                            const std::vector<std::string>& overrides = {});
  const Scene& scene() const { return scene_; }
  const std::string& source() const { return source_; }
  Scene with(const std::vector<std::string>& more_overrides) const;
  // The same document with more overrides applied for good (every later with() keeps them).
  void apply(const std::vector<std::string>& more_overrides);

 private:
  CaseDocument(toml::table root, std::string source);
  toml::table root_;  // the file's table, its overrides applied
  std::string source_;
  Scene scene_;
};

// The case text with the overrides applied, validated like parse_case, as TOML (comments are not
// kept) — a calibrated case file that `gwflow solve` loads as is.
std::string case_text_with(const std::string& toml_text, const std::string& source_name,
                           const std::vector<std::string>& overrides);

// The resolved parameters, every schema key with the value used (for summary.json and HDF5).
std::vector<std::pair<std::string, std::string>> resolved_parameters(const Scene& scene);

// Markdown table of the continuum schema (docs/user-guide.md).
std::string schema_markdown();

}  // namespace gwflow
