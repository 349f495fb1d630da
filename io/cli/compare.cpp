// Thin front end: read two profile files, compare them field by field on their common depths,
// write compare.csv, compare.json and a side-by-side plot.
#include "compare.hpp"
#include "common_options.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <optional>

#include "gwflow/io/output_dir.hpp"
#include "gwflow/io/plot.hpp"
#include "gwflow/io/profiles.hpp"

namespace gwflow::cli {
namespace fs = std::filesystem;

namespace {
struct CompareArgs {
  std::string a, b, out_dir = "out/compare";
  std::vector<std::string> fields{"alpha_s", "u_s", "u_f", "theta", "p_s"};
  bool fields_given = false;  // --fields named them: each must be in both files
  bool plot = true;
  bool verbose = false;  // -v: what each file holds, and where each field differs most (stderr)
};

// -v: a file's rows, depth range and columns, as compare read them.
void describe(const char* which, const std::string& path, const Profiles& p) {
  std::vector<std::string> names;
  for (const auto& [name, _] : p.columns) names.push_back(name);
  fmt::print(stderr, "{} = {}: {} depths, z {:.6g} to {:.6g} m; columns {}\n", which, path, p.z.size(),
             p.z.empty() ? 0.0 : p.z.front(), p.z.empty() ? 0.0 : p.z.back(), fmt::join(names, ","));
}

int run_compare(const CompareArgs& args) {
  std::optional<OutputDir> folder = prepare_output_dir(args.out_dir);
  if (!folder) return 2;
  Profiles a, b;
  try {
    a = Profiles::read(args.a);
    b = Profiles::read(args.b);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  if (args.verbose) {
    describe("A", args.a, a);
    describe("B", args.b, b);
  }
  // A field named by --fields that a file lacks is an error; of the default fields, one that is not
  // in both files (u_f of a dry run) is said, not compared.
  std::vector<std::string> not_compared;
  for (const auto& f : args.fields)
    for (const auto& [p, path] : {std::pair{&a, &args.a}, std::pair{&b, &args.b}})
      if (!p->has(f)) {
        if (args.fields_given) {
          fmt::print(stderr, "error: --fields {}: {} has no column '{}'\n", f, *path, f);
          return 2;
        }
        if (std::find(not_compared.begin(), not_compared.end(), f) == not_compared.end()) not_compared.push_back(f);
      }
  // On b's depths inside a's range; a is interpolated.
  const auto rows = compare_profiles(a, b, args.fields, true);
  if (rows.empty()) {
    fmt::print(stderr, "error: no field in common with values on a common depth range ({} vs {})\n", args.a, args.b);
    return 2;
  }
  for (const auto& f : args.fields)
    if (a.has(f) && b.has(f) && std::none_of(rows.begin(), rows.end(), [&](const FieldComparison& r) { return r.name == f; }))
      not_compared.push_back(f);  // no value at any common depth (an empty column)
  std::string csv = "field,points,left_out,outside_range,rms,max,relative_rms,relative_max\n";
  fmt::print("{:>9} {:>7} {:>12} {:>12} {:>12} {:>12}\n", "field", "points", "RMS", "max", "RMS/RMS(B)", "max/max|B|");
  for (const auto& r : rows) {
    csv += fmt::format("{},{},{},{},{:.6e},{:.6e},{:.6e},{:.6e}\n", r.name, r.points, r.left_out, r.outside, r.rms, r.max,
                       r.relative_rms, r.relative_max);
    fmt::print("{:>9} {:>7} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e}\n", r.name, r.points, r.rms, r.max, r.relative_rms,
               r.relative_max);
  }
  write_text(*folder, "compare.csv", csv);
  if (args.verbose)
    for (const auto& r : rows)
      fmt::print(stderr, "{}: largest |A − B| = {:.4e} at z = {:.6g} m (B's depth; A interpolated linearly in z)\n", r.name, r.max,
                 r.max_at_z);
  // What was not compared, said: nothing is dropped without a word.
  for (const auto& r : rows)
    if (r.left_out > 0)
      fmt::print(stderr, "warning: {}: {} of B's depths in range have no value in A or B (an empty field) and are left out\n",
                 r.name, r.left_out);
  if (!rows.empty() && rows.front().outside > 0)
    fmt::print(stderr, "warning: {} of B's {} depths lie outside A's z range ({:.4g} to {:.4g} m): compared on the {} inside it only\n",
               rows.front().outside, b.z.size(), a.z.front(), a.z.back(), b.z.size() - rows.front().outside);
  // And the other way: B covering only part of A (a reference cut short) leaves A's depths beyond
  // it unjudged. Beyond B's range by more than B's end spacing: two grids of one column, their
  // cell centres offset, are not a short B.
  if (b.z.size() >= 2) {
    const double lo = b.z.front() - (b.z[1] - b.z[0]), hi = b.z.back() + (b.z.back() - b.z[b.z.size() - 2]);
    const auto beyond = std::count_if(a.z.begin(), a.z.end(), [&](double z) { return z < lo || z > hi; });
    if (beyond > 0)
      fmt::print(stderr, "warning: {} of A's {} depths lie beyond B's z range ({:.4g} to {:.4g} m): A is not judged there\n",
                 beyond, a.z.size(), b.z.front(), b.z.back());
  }
  if (!not_compared.empty()) fmt::print("not compared (not in both files, or no values): {}\n", fmt::join(not_compared, ", "));
  nlohmann::json j;
  j["a"] = args.a;
  j["b"] = args.b;
  for (const auto& r : rows)
    j["fields"][r.name] = {{"points", r.points}, {"left_out", r.left_out}, {"outside_range", r.outside}, {"rms", r.rms},
                           {"max", r.max}, {"max_at_z_m", r.max_at_z}, {"relative_rms", r.relative_rms}, {"relative_max", r.relative_max}};
  j["not_compared"] = not_compared;
  write_text(*folder, "compare.json", j.dump(2) + "\n");
  if (args.plot)
    write_plot(*folder, "compare.png", "plot_compare.py", [&](const std::string& png) { return std::vector<std::string>{args.a, args.b, png}; });
  folder->commit({"compare.csv", "compare.json", "compare.png"});
  fmt::print("wrote {}/{{{}}}\n", args.out_dir, fmt::join(folder->written(), ","));
  return 0;
}
}  // namespace

void add_compare_command(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  auto* cmd = app.add_subcommand("compare", "compare two profile files (A against the reference B) field by field");
  add_quiet(cmd);
  cmd->add_option("a", args->a, "profiles to judge: profiles.csv, or a fields.h5 of gwflow solve")->required();
  cmd->add_option("b", args->b, "reference profiles (.csv or .h5)")->required();
  cmd->add_option("--out", args->out_dir, "output folder (default out/compare)");
  cmd->add_option("--fields", args->fields, "fields to compare, each in both files (default alpha_s,u_s,u_f,theta,p_s: those in both)")
      ->delimiter(',')
      ->each([args](const std::string&) { args->fields_given = true; });
  add_no_plot(cmd, args->plot, "compare.png");
  cmd->add_flag("--verbose,-v", args->verbose, "say what each file holds and where each field differs most (on stderr)");
  cmd->callback([args]() { throw CLI::RuntimeError(run_compare(*args)); });
}

}  // namespace gwflow::cli
