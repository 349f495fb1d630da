// Thin front end: read two profile files, compare them field by field on their common depths,
// write compare.csv, compare.json and a side-by-side plot.
#include "compare.hpp"
#include "common_options.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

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
  bool plot = true;
};

int run_compare(const CompareArgs& args) {
  std::optional<OutputDir> folder = prepare_output_dir(args.out_dir);
  if (!folder) return 2;
  Profiles a, b;
  try {
    a = Profiles::read_csv(args.a);
    b = Profiles::read_csv(args.b);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  // On b's depths inside a's range; a is interpolated.
  const auto rows = compare_profiles(a, b, args.fields, true);
  if (rows.empty()) {
    fmt::print(stderr, "error: no field in common with values on a common depth range ({} vs {})\n", args.a, args.b);
    return 2;
  }
  std::string csv = "field,points,rms,max,relative_rms,relative_max\n";
  fmt::print("{:>9} {:>7} {:>12} {:>12} {:>12} {:>12}\n", "field", "points", "RMS", "max", "RMS/RMS(B)", "max/max|B|");
  for (const auto& r : rows) {
    csv += fmt::format("{},{},{:.6e},{:.6e},{:.6e},{:.6e}\n", r.name, r.points, r.rms, r.max, r.relative_rms, r.relative_max);
    fmt::print("{:>9} {:>7} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e}\n", r.name, r.points, r.rms, r.max, r.relative_rms,
               r.relative_max);
  }
  write_text(*folder, "compare.csv", csv);
  nlohmann::json j;
  j["a"] = args.a;
  j["b"] = args.b;
  for (const auto& r : rows)
    j["fields"][r.name] = {{"points", r.points}, {"rms", r.rms}, {"max", r.max}, {"relative_rms", r.relative_rms},
                           {"relative_max", r.relative_max}};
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
  cmd->add_option("a", args->a, "profiles.csv to judge")->required();
  cmd->add_option("b", args->b, "reference profiles.csv")->required();
  cmd->add_option("--out", args->out_dir, "output folder (default out/compare)");
  cmd->add_option("--fields", args->fields, "fields to compare (default alpha_s u_s u_f theta p_s)")->delimiter(',');
  add_no_plot(cmd, args->plot, "compare.png");
  cmd->callback([args]() { throw CLI::RuntimeError(run_compare(*args)); });
}

}  // namespace gwflow::cli
