// gwflow: one command-line front end, one subcommand per verb.
#include <CLI/CLI.hpp>

#include "../continuum/cli/solve.hpp"
#include "../continuum/cli/sweep.hpp"
#include "../calibrate/cli/calibrate.hpp"
#include "../io/cli/compare.hpp"
#include "../coarsegrain/cli/cg.hpp"
#include "../dem/cli/dem.hpp"

int main(int argc, char** argv) {
  CLI::App app{"gwflow — saturated granular–water flows down inclines"};
  app.require_subcommand(1);
  gwflow::cli::add_solve_command(app);
  gwflow::cli::add_keys_command(app);
  gwflow::cli::add_sweep_command(app);
  gwflow::cli::add_compare_command(app);
  gwflow::cli::add_calibrate_command(app);
  gwflow::cli::add_cg_command(app);
  gwflow::cli::add_dem_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return 0;
}
