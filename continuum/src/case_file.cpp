#include "gwflow/continuum/case_file.hpp"

#include <fmt/core.h>
#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace gwflow {
namespace {

constexpr double kInf = INFINITY;

KeySpec num(std::string path, bool required, std::string fallback, double lo, bool lo_open, double hi,
            bool hi_open, std::string meaning, std::string when = "") {
  return KeySpec{std::move(path), KeySpec::number, required, std::move(fallback), lo, hi, lo_open, hi_open, {},
                 std::move(meaning), std::move(when)};
}
KeySpec text(std::string path, bool required, std::string fallback, std::vector<std::string> choices,
             std::string meaning) {
  return KeySpec{std::move(path), KeySpec::text, required, std::move(fallback), 0, 0, false, false,
                 std::move(choices), std::move(meaning), ""};
}

}  // namespace

const std::vector<KeySpec>& case_schema() {
  static const std::vector<KeySpec> schema = {
      text("scene.name", false, "", {}, "case name; default: the file name without .toml"),
      text("scene.bed", true, "", {"erodible", "rigid"}, "bed type: no slip (erodible) or Johnson–Jackson walls (rigid, Eqs. 20–21)"),
      text("scene.fluid", true, "", {"water", "none"}, "`none` is a dry scene: no fluid equation, drag, buoyancy; e = e_d"),
      num("scene.slope_deg", true, "", 0, true, 90, true, "θ, bed inclination [°]"),
      num("scene.depth", true, "", 0, true, kInf, true, "h, flow (water) depth = domain height [m]"),
      num("scene.channel_width", true, "", 0, true, kInf, false, "W, channel width for sidewall friction [m]; inf removes the term"),
      num("scene.mean_solid_fraction", true, "", 0, true, 1, true, "α0: ∫₀ʰ αs dz = α0 h (Table 1)"),
      num("scene.gravity", false, "9.81", 0, true, kInf, true, "g [m/s²]"),
      num("grains.diameter", true, "", 0, true, kInf, true, "ds [m]"),
      num("grains.density", true, "", 0, true, kInf, true, "ρs [kg/m³]"),
      num("grains.restitution_dry", true, "", 0, false, 1, false, "e_d, dry restitution coefficient (Eq. 11)"),
      num("grains.friction_angle_deg", true, "", 0, true, 90, true, "φ, internal friction angle [°] (Eq. 18)"),
      num("grains.sidewall_friction", true, "", 0, false, kInf, true, "μw, grain–sidewall friction coefficient (Eq. 4)"),
      num("fluid.density", true, "", 0, true, kInf, true, "ρf [kg/m³]", "scene.fluid = water"),
      num("fluid.viscosity", true, "", 0, true, kInf, true, "μf [Pa s]", "scene.fluid = water"),
      num("friction.alpha_min", true, "", 0, true, 1, true, "α_min, loose packing (Eq. 19)"),
      num("friction.alpha_max", true, "", 0, true, 1, true, "α_max, close packing (Eq. 19)"),
      num("friction.coefficient", true, "", 0, false, kInf, true, "η of Eq. 19 (not (1+e)/2)"),
      num("friction.exponent_1", true, "", 1, false, kInf, true, "γ1 of Eq. 19 (≥ 1 keeps p_s^f continuous at α_min)"),
      num("friction.exponent_2", true, "", 0, true, kInf, true, "γ2 of Eq. 19"),
      num("friction.alpha_delta_min", false, "0.05", 0, true, 1, true, "johnson_jackson only: floor of α_max − αs (OpenFOAM alphaDeltaMin)"),
      num("wall.specularity", true, "", 0, false, 1, false, "ψ, wall roughness / specularity (Eqs. 20–21)", "scene.bed = rigid"),
      num("wall.restitution", true, "", 0, false, 1, false, "e_w, particle–wall restitution (Eq. 21)", "scene.bed = rigid"),
      num("wall.friction_angle_deg", false, "", 0, false, 90, true, "φ_w, wall friction angle [°]; default φ (the paper's tan φ in Eq. 20)"),
      text("closures.drag", false, "paper", {"paper", "gidaspow1994", "blended"}, "Eq. 6: as printed | textbook Gidaspow | paper's branches blended smoothly at αs = 0.2"),
      text("closures.restitution", false, "stokes", {"stokes", "constant"}, "Eq. 11 e(St) clipped to [0, e_d] | e = e_d"),
      text("closures.frictional_stress", false, "paper", {"paper", "johnson_jackson"}, "Eqs. 18–19 | OpenFOAM's JohnsonJackson (μ = 0.5 s · p_f sin φ)"),
      text("closures.fluid_fluctuation", false, "koch_sangani", {"koch_sangani", "paper_printed"}, "Γ of Eq. 14 with √(πΘ) | as printed (√π Θ)"),
      KeySpec{"numerics.cells", KeySpec::integer, false, "200", 4, 1e6, false, false, {}, "N, cells over the depth", ""},
      text("numerics.grid", false, "uniform", {"uniform", "bed_refined"}, "cell sizes: uniform, or growing geometrically from the bed"),
      num("numerics.bed_refinement", false, "4", 1, false, 1e3, false, "bed_refined: top-cell / bed-cell size ratio"),
      num("numerics.strain_rate_regularisation", false, "1e-3", 0, true, kInf, true, "Ŝ_r: Ŝ → √(Ŝ² + Ŝ_r²) in Eq. 18 [1/s]"),
      num("numerics.sign_velocity", false, "1e-4", 0, true, kInf, true, "width of the smooth sign(u) of wall friction [m/s]"),
      num("numerics.restitution_clip_width", false, "0.02", 0, false, 1, true, "width of the C¹ clip of Eq. 11 (units of e)"),
      num("numerics.tolerance", false, "1e-10", 0, true, 1, true, "Newton: max scaled residual"),
      KeySpec{"numerics.max_iterations", KeySpec::integer, false, "200", 1, 1e6, false, false, {}, "Newton iterations per solve", ""},
      KeySpec{"numerics.continuation", KeySpec::boolean, false, "true", 0, 0, false, false, {}, "cold starts follow the homotopy from the easy scene", ""},
      KeySpec{"numerics.grid_sequencing", KeySpec::boolean, false, "true", 0, 0, false, false, {}, "cold starts on N ≥ 100: solve on N/2^k ≥ 50 cells first, then refine by warm starts", ""},
  };
  return schema;
}

namespace {

std::string range_text(const KeySpec& k) {
  if (k.kind == KeySpec::text) {
    std::string s;
    for (size_t i = 0; i < k.choices.size(); ++i) s += (i ? " | " : "") + k.choices[i];
    return s.empty() ? "text" : s;
  }
  if (k.kind == KeySpec::boolean) return "true | false";
  auto show = [](double v) { return std::isinf(v) ? std::string(v > 0 ? "inf" : "-inf") : fmt::format("{:g}", v); };
  return fmt::format("{}{}, {}{}", k.lo_open ? "(" : "[", show(k.lo), show(k.hi), k.hi_open ? ")" : "]");
}

std::vector<std::string> split(const std::string& s, char c) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, c)) out.push_back(part);
  return out;
}

void apply_override(toml::table& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw CaseError(fmt::format("--set '{}': expected key=value, e.g. scene.slope_deg=20", assignment));
  std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  auto trim = [](std::string& t) {
    t.erase(0, t.find_first_not_of(" \t"));
    t.erase(t.find_last_not_of(" \t") + 1);
  };
  trim(key);
  trim(value);
  const auto parts = split(key, '.');
  toml::table* table = &root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    auto* node = table->get(parts[i]);
    if (!node) {
      table->insert(parts[i], toml::table{});
      node = table->get(parts[i]);
    }
    table = node->as_table();
    if (!table) throw CaseError(fmt::format("--set '{}': '{}' is not a table", assignment, parts[i]));
  }
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{};
    parsed.insert("v", value);  // bare text, e.g. --set scene.bed=rigid
  }
  table->insert_or_assign(parts.back(), *parsed.get("v"));
}

class Reader {
 public:
  Reader(const toml::table& root, std::string source) : root_(root), source_(std::move(source)) {}

  void check_unknown_keys() const {
    std::map<std::string, std::set<std::string>> valid;  // section -> keys
    for (const auto& k : case_schema()) {
      const auto dot = k.path.find('.');
      valid[k.path.substr(0, dot)].insert(k.path.substr(dot + 1));
    }
    for (const auto& [section, node] : root_) {
      const std::string name(section.str());
      const auto it = valid.find(name);
      if (it == valid.end()) {
        std::string names;
        for (const auto& [s, _] : valid) names += (names.empty() ? "" : ", ") + s;
        throw CaseError(fmt::format("{}: unknown section [{}]; valid sections: {}", source_, name, names));
      }
      const auto* table = node.as_table();
      if (!table) throw CaseError(fmt::format("{}: '{}' must be a table [{}]", source_, name, name));
      for (const auto& [key, _] : *table) {
        if (!it->second.count(std::string(key.str()))) {
          std::string names;
          for (const auto& v : it->second) names += (names.empty() ? "" : ", ") + v;
          throw CaseError(fmt::format("{}: unknown key '{}.{}'; valid keys in [{}]: {}", source_, name,
                                      key.str(), name, names));
        }
      }
    }
  }

  const KeySpec& spec(const std::string& path) const {
    for (const auto& k : case_schema())
      if (k.path == path) return k;
    throw std::logic_error("no schema entry " + path);
  }


  bool required_now(const KeySpec& k) const {
    if (!k.required) return false;
    if (k.required_when.empty()) return true;
    const auto parts = split(k.required_when, '=');
    std::string key = parts[0], value = parts[1];
    key.erase(key.find_last_not_of(' ') + 1);
    value.erase(0, value.find_first_not_of(' '));
    return get_text(key) == value;
  }

  toml::node_view<const toml::node> node(const KeySpec& k) const { return root_.at_path(k.path); }

  double number(const std::string& path) const {
    const KeySpec& k = spec(path);
    double v;
    const auto n = node(k);
    if (!n) {
      if (required_now(k)) throw missing(k);
      if (k.fallback.empty()) return NAN;
      v = toml::parse("v = " + k.fallback)["v"].value<double>().value();
    } else if (auto d = n.value<double>()) {
      v = *d;
    } else {
      throw CaseError(fmt::format("{}: '{}' must be a number in {} ({})", source_, path, range_text(k), k.meaning));
    }
    if (std::isnan(v) || (k.lo_open ? !(v > k.lo) : !(v >= k.lo)) || (k.hi_open ? !(v < k.hi) : !(v <= k.hi)))
      throw CaseError(fmt::format("{}: '{}' = {} is outside the allowed range {} ({})", source_, path, v,
                                  range_text(k), k.meaning));
    return v;
  }

  int integer(const std::string& path) const {
    const KeySpec& k = spec(path);
    const auto n = node(k);
    int64_t v;
    if (!n) v = std::stoll(k.fallback);
    else if (auto i = n.value_exact<int64_t>()) v = *i;
    else throw CaseError(fmt::format("{}: '{}' must be an integer in {} ({})", source_, path, range_text(k), k.meaning));
    if (v < k.lo || v > k.hi)
      throw CaseError(fmt::format("{}: '{}' = {} is outside the allowed range {} ({})", source_, path, v,
                                  range_text(k), k.meaning));
    return static_cast<int>(v);
  }

  bool boolean(const std::string& path) const {
    const KeySpec& k = spec(path);
    const auto n = node(k);
    if (!n) return k.fallback == "true";
    if (auto b = n.value_exact<bool>()) return *b;
    throw CaseError(fmt::format("{}: '{}' must be true or false ({})", source_, path, k.meaning));
  }

  std::string get_text(const std::string& path) const {
    const KeySpec& k = spec(path);
    const auto n = node(k);
    if (!n) {
      if (required_now(k)) throw missing(k);
      return k.fallback;
    }
    auto s = n.value_exact<std::string>();
    if (!s) throw CaseError(fmt::format("{}: '{}' must be a string, one of {} ({})", source_, path, range_text(k), k.meaning));
    if (!k.choices.empty() && std::find(k.choices.begin(), k.choices.end(), *s) == k.choices.end())
      throw CaseError(fmt::format("{}: '{}' = \"{}\" is not one of {}", source_, path, *s, range_text(k)));
    return *s;
  }

  CaseError missing(const KeySpec& k) const {
    return CaseError(fmt::format("{}: missing key '{}' ({}; allowed {}){}", source_, k.path, k.meaning, range_text(k),
                                 k.required_when.empty() ? "" : ", required when " + k.required_when));
  }

 private:
  const toml::table& root_;
  std::string source_;
};

std::string stem(const std::string& path) {
  auto slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  if (base.size() > 5 && base.substr(base.size() - 5) == ".toml") base.resize(base.size() - 5);
  return base;
}

}  // namespace

Scene parse_case(const std::string& toml_text, const std::string& source, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw CaseError(fmt::format("{}: not valid TOML: {} (line {})", source, e.description(),
                                e.source().begin.line));
  }
  for (const auto& o : overrides) apply_override(root, o);
  Reader in(root, source);
  in.check_unknown_keys();

  Scene s;
  s.name = in.get_text("scene.name");
  if (s.name.empty()) s.name = stem(source);
  s.bed = in.get_text("scene.bed") == "rigid" ? BedType::rigid : BedType::erodible;
  s.fluid = in.get_text("scene.fluid") == "water" ? FluidType::water : FluidType::none;
  s.slope = degrees_to_radians(in.number("scene.slope_deg"));
  s.depth = in.number("scene.depth");
  s.channel_width = in.number("scene.channel_width");
  s.mean_solid_fraction = in.number("scene.mean_solid_fraction");
  s.gravity = in.number("scene.gravity");
  s.grains.diameter = in.number("grains.diameter");
  s.grains.density = in.number("grains.density");
  s.grains.restitution_dry = in.number("grains.restitution_dry");
  s.grains.friction_angle = degrees_to_radians(in.number("grains.friction_angle_deg"));
  s.grains.sidewall_friction = in.number("grains.sidewall_friction");
  if (s.has_fluid()) {
    s.fluid_properties.density = in.number("fluid.density");
    s.fluid_properties.viscosity = in.number("fluid.viscosity");
    if (!(s.fluid_properties.density < s.grains.density))
      throw CaseError(fmt::format("{}: 'fluid.density' = {} must be below 'grains.density' = {} (grains that float "
                                  "have no bed)", source, s.fluid_properties.density, s.grains.density));
  }
  s.friction.alpha_min = in.number("friction.alpha_min");
  s.friction.alpha_max = in.number("friction.alpha_max");
  s.friction.coefficient = in.number("friction.coefficient");
  s.friction.exponent_1 = in.number("friction.exponent_1");
  s.friction.exponent_2 = in.number("friction.exponent_2");
  s.friction.alpha_delta_min = in.number("friction.alpha_delta_min");
  s.friction.friction_angle = s.grains.friction_angle;
  if (!(s.friction.alpha_min < s.friction.alpha_max))
    throw CaseError(fmt::format("{}: 'friction.alpha_min' = {} must be below 'friction.alpha_max' = {}", source,
                                s.friction.alpha_min, s.friction.alpha_max));
  if (!(s.mean_solid_fraction < s.friction.alpha_max))
    throw CaseError(fmt::format("{}: 'scene.mean_solid_fraction' = {} must be below 'friction.alpha_max' = {} "
                                "(the grains must fit in the column)", source, s.mean_solid_fraction, s.friction.alpha_max));
  if (s.bed == BedType::rigid) {
    s.wall.specularity = in.number("wall.specularity");
    s.wall.restitution = in.number("wall.restitution");
  }
  const double wall_angle = in.number("wall.friction_angle_deg");
  s.wall.friction_angle = std::isnan(wall_angle) ? s.grains.friction_angle : degrees_to_radians(wall_angle);

  using namespace closures;
  const std::string drag = in.get_text("closures.drag");
  s.closures.drag = drag == "paper" ? DragModel::paper : drag == "gidaspow1994" ? DragModel::gidaspow1994 : DragModel::blended;
  s.closures.restitution = in.get_text("closures.restitution") == "stokes" ? RestitutionModel::stokes : RestitutionModel::constant;
  s.closures.frictional_stress = in.get_text("closures.frictional_stress") == "paper" ? FrictionalStressModel::paper
                                                                                     : FrictionalStressModel::johnson_jackson;
  s.closures.fluid_fluctuation = in.get_text("closures.fluid_fluctuation") == "koch_sangani"
                                     ? FluidFluctuationModel::koch_sangani : FluidFluctuationModel::paper_printed;

  s.numerics.cells = in.integer("numerics.cells");
  s.numerics.grid = in.get_text("numerics.grid") == "uniform" ? GridKind::uniform : GridKind::bed_refined;
  s.numerics.bed_refinement = in.number("numerics.bed_refinement");
  s.numerics.strain_rate_regularisation = in.number("numerics.strain_rate_regularisation");
  s.numerics.sign_velocity = in.number("numerics.sign_velocity");
  s.numerics.restitution_clip_width = in.number("numerics.restitution_clip_width");
  s.numerics.tolerance = in.number("numerics.tolerance");
  s.numerics.max_iterations = in.integer("numerics.max_iterations");
  s.numerics.continuation = in.boolean("numerics.continuation");
  s.numerics.grid_sequencing = in.boolean("numerics.grid_sequencing");
  return s;
}

std::string case_text_with(const std::string& toml_text, const std::string& source,
                           const std::vector<std::string>& overrides) {
  parse_case(toml_text, source, overrides);  // refuse what parse_case refuses
  toml::table root = toml::parse(toml_text, source);
  for (const auto& o : overrides) apply_override(root, o);
  std::stringstream out;
  out << root << "\n";
  return out.str();
}

std::string read_case_text(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw CaseError(fmt::format("{}: cannot open the case file", path));
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

Scene load_case(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_case(read_case_text(path), path, overrides);
}

std::vector<std::pair<std::string, std::string>> resolved_parameters(const Scene& s) {
  using namespace closures;
  auto g = [](double v) { return std::isinf(v) ? std::string("inf") : fmt::format("{}", v); };
  const char* drag[] = {"paper", "gidaspow1994", "blended"};
  return {
      {"scene.name", s.name},
      {"scene.bed", s.bed == BedType::rigid ? "rigid" : "erodible"},
      {"scene.fluid", s.has_fluid() ? "water" : "none"},
      {"scene.slope_deg", g(radians_to_degrees(s.slope))},
      {"scene.depth", g(s.depth)},
      {"scene.channel_width", g(s.channel_width)},
      {"scene.mean_solid_fraction", g(s.mean_solid_fraction)},
      {"scene.gravity", g(s.gravity)},
      {"grains.diameter", g(s.grains.diameter)},
      {"grains.density", g(s.grains.density)},
      {"grains.restitution_dry", g(s.grains.restitution_dry)},
      {"grains.friction_angle_deg", g(radians_to_degrees(s.grains.friction_angle))},
      {"grains.sidewall_friction", g(s.grains.sidewall_friction)},
      {"fluid.density", s.has_fluid() ? g(s.fluid_properties.density) : ""},
      {"fluid.viscosity", s.has_fluid() ? g(s.fluid_properties.viscosity) : ""},
      {"friction.alpha_min", g(s.friction.alpha_min)},
      {"friction.alpha_max", g(s.friction.alpha_max)},
      {"friction.coefficient", g(s.friction.coefficient)},
      {"friction.exponent_1", g(s.friction.exponent_1)},
      {"friction.exponent_2", g(s.friction.exponent_2)},
      {"friction.alpha_delta_min", g(s.friction.alpha_delta_min)},
      {"wall.specularity", s.bed == BedType::rigid ? g(s.wall.specularity) : ""},
      {"wall.restitution", s.bed == BedType::rigid ? g(s.wall.restitution) : ""},
      {"wall.friction_angle_deg", g(radians_to_degrees(s.wall.friction_angle))},
      {"closures.drag", drag[static_cast<int>(s.closures.drag)]},
      {"closures.restitution", s.closures.restitution == RestitutionModel::stokes ? "stokes" : "constant"},
      {"closures.frictional_stress", s.closures.frictional_stress == FrictionalStressModel::paper ? "paper" : "johnson_jackson"},
      {"closures.fluid_fluctuation", s.closures.fluid_fluctuation == FluidFluctuationModel::koch_sangani ? "koch_sangani" : "paper_printed"},
      {"numerics.cells", std::to_string(s.numerics.cells)},
      {"numerics.grid", s.numerics.grid == GridKind::uniform ? "uniform" : "bed_refined"},
      {"numerics.bed_refinement", g(s.numerics.bed_refinement)},
      {"numerics.strain_rate_regularisation", g(s.numerics.strain_rate_regularisation)},
      {"numerics.sign_velocity", g(s.numerics.sign_velocity)},
      {"numerics.restitution_clip_width", g(s.numerics.restitution_clip_width)},
      {"numerics.tolerance", g(s.numerics.tolerance)},
      {"numerics.max_iterations", std::to_string(s.numerics.max_iterations)},
      {"numerics.continuation", s.numerics.continuation ? "true" : "false"},
      {"numerics.grid_sequencing", s.numerics.grid_sequencing ? "true" : "false"},
  };
}

std::string schema_markdown() {
  std::string out = "| key | type / allowed | default | meaning |\n|---|---|---|---|\n";
  for (const auto& k : case_schema()) {
    std::string def = k.required ? (k.required_when.empty() ? "required" : "required when " + k.required_when)
                                 : (k.fallback.empty() ? "—" : "`" + k.fallback + "`");
    out += fmt::format("| `{}` | {} | {} | {} |\n", k.path, range_text(k), def, k.meaning);
  }
  return out;
}

}  // namespace gwflow
