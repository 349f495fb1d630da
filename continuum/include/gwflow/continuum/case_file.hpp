#pragma once
// Case files: TOML in SI units (angles in degrees, named *_deg). Every key is declared once in a
// schema (case_schema()) with its type, range, default and meaning; parsing, validation, the
// README's key table and `gwflow keys` all read that one schema.
#include <stdexcept>
#include <string>
#include <vector>

#include "gwflow/continuum/scene.hpp"

namespace gwflow {

// A refused case: the message names the key and what is allowed. The CLI exits with status 2.
class CaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct KeySpec {
  std::string path;                  // dotted TOML path, e.g. "scene.slope_deg"
  enum Kind { number, integer, text, boolean } kind;
  bool required;                     // else `fallback` applies
  std::string fallback;              // default, as TOML text ("" when required)
  double lo, hi;                     // allowed range for numbers
  bool lo_open, hi_open;             // open ends of the range
  std::vector<std::string> choices;  // allowed values for text
  std::string meaning;               // symbol, units, where it comes from
  std::string required_when;         // "" or a condition, e.g. "scene.fluid = water"
};

const std::vector<KeySpec>& case_schema();

// The text of a case file (CaseError naming it if it cannot be read).
std::string read_case_text(const std::string& path);

// Parse a case file; each override is "dotted.key=value" (value in TOML syntax, or bare text).
Scene load_case(const std::string& path, const std::vector<std::string>& overrides = {});
Scene parse_case(const std::string& toml_text, const std::string& source_name,
                 const std::vector<std::string>& overrides = {});

// The case text with the overrides applied, validated like parse_case, as TOML (comments are not
// kept) — a calibrated case file that `gwflow solve` loads as is.
std::string case_text_with(const std::string& toml_text, const std::string& source_name,
                           const std::vector<std::string>& overrides);

// The resolved parameters, every schema key with the value used (for summary.json and HDF5).
std::vector<std::pair<std::string, std::string>> resolved_parameters(const Scene& scene);

// Markdown table of the schema (README).
std::string schema_markdown();

}  // namespace gwflow
