// Thin front end: read two profile files, compare them field by field on their common depths,
// write compare.csv, compare.json and a side-by-side plot.
#include "compare.hpp"

#include <fmt/core.h>
#include <fmt/os.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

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
  fs::create_directories(args.out_dir);
  auto csv = fmt::output_file((fs::path(args.out_dir) / "compare.csv").string());
  csv.print("field,points,rms,max,relative_rms,relative_max\n");
  fmt::print("{:>9} {:>7} {:>12} {:>12} {:>12} {:>12}\n", "field", "points", "RMS", "max", "RMS/RMS(B)", "max/max|B|");
  for (const auto& r : rows) {
    csv.print("{},{},{:.6e},{:.6e},{:.6e},{:.6e}\n", r.name, r.points, r.rms, r.max, r.relative_rms, r.relative_max);
    fmt::print("{:>9} {:>7} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e}\n", r.name, r.points, r.rms, r.max, r.relative_rms,
               r.relative_max);
  }
  csv.close();
  nlohmann::json j;
  j["a"] = args.a;
  j["b"] = args.b;
  for (const auto& r : rows)
    j["fields"][r.name] = {{"points", r.points}, {"rms", r.rms}, {"max", r.max}, {"relative_rms", r.relative_rms},
                           {"relative_max", r.relative_max}};
  std::ofstream(fs::path(args.out_dir) / "compare.json") << j.dump(2) << "\n";
  if (args.plot) {
    const fs::path png = fs::path(args.out_dir) / "compare.png";
    run_plot_script("plot_compare.py", {args.a, args.b, png.string()}, png.string());
  }
  fmt::print("wrote {}/{{compare.csv,compare.json{}}}\n", args.out_dir, args.plot ? ",compare.png" : "");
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
  cmd->add_flag("!--no-plot", args->plot, "do not draw compare.png");
  cmd->callback([args]() { throw CLI::RuntimeError(run_compare(*args)); });
}

}  // namespace gwflow::cli
