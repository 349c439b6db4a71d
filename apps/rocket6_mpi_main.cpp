// rocket6-mpi: `rocket6 mc` and `rocket6 sweep` on MPI ranks (mpirun -n K rocket6-mpi mc|sweep
// ...), a program of its own: rocket6 is linked statically but for libc and NLopt, an MPI library
// dynamically (it loads its transports as plug-ins). The options are rocket6's; --threads is per
// rank (default 1, one rank a core). Argument parsing only: mc::MpiCampaignCommand,
// sweep::MpiSweepCommand.
#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include "mc/mpi_campaign.hpp"
#include "options.hpp"
#include "sweep/mpi_sweep.hpp"

int main(int argc, char** argv) {
  rocket6::mc::MpiWorld world(&argc, &argv);
  CLI::App app{
      "rocket6-mpi: rocket6's campaigns and sweeps on MPI ranks (mpirun -n K rocket6-mpi mc|sweep "
      "...): runs.csv, statistics.json and sweep.csv are the bytes of rocket6's for any number "
      "of ranks and threads. Exit status as rocket6's (docs/cluster.md)."};
  app.require_subcommand(1);
  rocket6::apps::McOptions mc;
  mc.request.threads = 1;
  mc.Add(app, "Monte Carlo campaign on the job's ranks, as 'rocket6 mc'; rank 0 writes it",
         "Worker threads of each rank (default 1)");
  rocket6::apps::SweepOptions sweep;
  sweep.request.threads = 1;
  sweep.Add(app, "Worker threads of each rank (default 1)");
  try {
    app.parse(argc, argv);
    // The seed, the step, mc --resume DIR (every rank reads campaign.json).
    *mc.cmd ? mc.Resolve() : static_cast<void>(sweep.Resolve());
  } catch (const std::exception& e) {  // a usage error, or an input error of Resolve's
    // The same arguments on every rank: rank 0 alone speaks.
    const auto* parse = dynamic_cast<const CLI::ParseError*>(&e);
    if (parse && parse->get_exit_code() == 0) return world.rank() == 0 ? app.exit(*parse) : 0;
    if (world.rank() == 0)
      fmt::print(stderr, "rocket6: error: {}\n", rocket6::runner::OneLine(e.what()));
    return rocket6::output::kExitInputError;
  }
  if (*sweep.cmd) return rocket6::sweep::MpiSweepCommand(world, sweep.request);
  rocket6::mc::CampaignRequest& m = mc.request;
  return rocket6::mc::MpiCampaignCommand(
      world, m,
      rocket6::runner::SourceOf(m.scenario, m.overrides, false, m.physics, ROCKET6_DATA_DIR),
      mc.seed);
}
