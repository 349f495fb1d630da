// gwflow: one command-line front end, one subcommand per verb.
#include <CLI/CLI.hpp>

#include "../continuum/cli/solve.hpp"
#include "../continuum/cli/sweep.hpp"
#include "../continuum/cli/run.hpp"
#include "../continuum/cli/foam.hpp"
#include "../continuum/cli/shear.hpp"
#include "../calibrate/cli/calibrate.hpp"
#include "../io/cli/compare.hpp"
#include "../coarsegrain/cli/cg.hpp"
#include "../dem/cli/dem.hpp"
#include "../calibrate/cli/closures.hpp"
#include "gwflow/continuum/case_file.hpp"
#include "gwflow/dem/dem_case.hpp"
#include "gwflow/io/output_dir.hpp"

#include <fmt/core.h>

int main(int argc, char** argv) {
  CLI::App app{"gwflow — saturated granular–water flows down inclines"};
  app.require_subcommand(1);
  gwflow::cli::add_solve_command(app);
  {  // every case-file key of a schema, its range, default and meaning (docs/user-guide.md's tables)
    auto* keys = app.add_subcommand("keys", "print every case-file key, its range, default and meaning");
    auto dem = std::make_shared<bool>(false);
    keys->add_flag("--dem", *dem, "the DEM case keys (gwflow dem) instead of the continuum ones");
    keys->callback([dem]() {
      fmt::print("{}", *dem ? gwflow::schema_markdown(gwflow::dem::dem_schema()) : gwflow::schema_markdown());
    });
  }
  gwflow::cli::add_sweep_command(app);
  gwflow::cli::add_run_command(app);
  gwflow::cli::add_stability_command(app);
  gwflow::cli::add_foam_command(app);
  gwflow::cli::add_shear_command(app);
  gwflow::cli::add_compare_command(app);
  gwflow::cli::add_calibrate_command(app);
  gwflow::cli::add_cg_command(app);
  gwflow::cli::add_dem_command(app);
  gwflow::cli::add_closures_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const gwflow::OutputError& e) {  // a file that could not be written after the work: it is said, never half there
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {  // what no subcommand caught: a clear line, never `terminate`
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
