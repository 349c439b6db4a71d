// Sweeps on MPI ranks (rocket6-mpi sweep): rank 0 owns the sweep directory and runs RunSweep,
// flying points on its own threads and handing the others out to the other ranks one point at
// a time, on demand (a point is a whole run or payload search, so the hand-out costs nothing
// beside it); rows come back as PointRow's text, so sweep.csv is the same bytes as one
// process's for any number of ranks and threads. Built with rocket6_mc_mpi, when CMake finds
// MPI; like the campaigns, no MPI call waits blocking.
#pragma once

#include "mc/mpi_campaign.hpp"
#include "sweep/sweep.hpp"

namespace rocket6::sweep {

/// rocket6-mpi sweep: every rank reads the request (OptionsOf; a failure on any is printed
/// once, by the lowest failing rank); rank 0 runs RunSweep with the other ranks as its
/// RemotePoints, prints the sweep's line (unless quiet) and draws its figures. A failure
/// before a point is handed out is every rank's exit status, printed by rank 0; later, the
/// failing rank prints it and aborts the job (the rows written stay: --resume). Single-run
/// points and capability maps only (a sweep of campaigns: rocket6 sweep, or shards).
/// Returns every rank's exit status.
int MpiSweepCommand(mc::MpiWorld& world, SweepRequest request);

}  // namespace rocket6::sweep
