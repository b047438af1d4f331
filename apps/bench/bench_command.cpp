// `vantage bench`: the options of every benchmark mode on one subcommand; the modes --dem,
// --optimize, --setcover, --tour and --trajectory replace the default kernel scenes.
#include <memory>

#include "bench.hpp"
#include "vantage/core/error.hpp"

namespace vantage::bench {

void setup_bench(CLI::App& app) {
  auto opt = std::make_shared<KernelBenchOptions>();
  auto* sub = app.add_subcommand("bench", "Benchmark the visibility kernel against a bare Embree loop over the same rays");
  sub->add_option("--scene", opt->scenes, "Procedural scenes to run: mountains, city (default both), none");
  sub->add_option("--mesh", opt->meshes, "Also benchmark these mesh files (cameras 60 m above the surface)");
  sub->add_option("--mountain-triangles", opt->mountain_triangles, "Triangles of the mountain mesh (default 2000000)");
  sub->add_option("--city-triangles", opt->city_triangles, "Triangles of the city mesh (default 120000)");
  sub->add_option("--cameras-per-side", opt->cameras_per_side, "Camera lattice n x n (default 10)");
  sub->add_option("--samples", opt->samples_millions, "Target samples, millions (default 1)");
  auto* repeats_flag =
      sub->add_option("--repeats", opt->repeats, "Timed runs per measurement; the median is reported (default 11)");
  sub->add_flag("--json", opt->json, "One JSON object per scene on stdout");
  sub->add_flag("!--no-scaling", opt->scaling, "Skip the 1-thread run");
  // --dem [FILE]: the DEM benchmark (dem_bench.cpp) instead of the scenes.
  auto dem = std::make_shared<DemBenchOptions>();
  auto* dem_flag = sub->add_option("--dem", dem->dem,
                                   "Run the DEM benchmark instead: resample FILE (default: the shared Rainier UTM crop), "
                                   "audit cameras against GDAL's viewshed")
                       ->expected(0, 1);
  sub->add_option("--dem-size", dem->size, "DEM benchmark: cells per side after resampling (default 4000)");
  sub->add_option("--dem-cameras", dem->cameras, "DEM benchmark: cameras (default 200)");
  // --optimize MESH: optimizer time over one audit (optimize_bench.cpp).
  auto optb = std::make_shared<OptimizeBenchOptions>();
  auto* opt_flag = sub->add_option("--optimize", optb->mesh,
                                   "Run the optimizer benchmark instead: a lattice plan over MESH, optimize time / one audit");
  sub->add_option("--optimize-side", optb->side, "Optimizer benchmark: waypoints per lattice side (default 10 = 100)");
  sub->add_option("--optimize-height", optb->height_m, "Optimizer benchmark: input height above the surface, m (default 60)");
  // --setcover: lazy greedy over synthetic visible sets (setcover_bench.cpp).
  auto sc = std::make_shared<SetCoverBenchOptions>();
  auto sc_on = std::make_shared<bool>(false);  // CLI11 writes the flag here; the callback keeps it alive
  auto* sc_flag = sub->add_flag("--setcover", *sc_on, "Run the greedy set cover benchmark instead (10k candidates x 1M samples)");
  sub->add_option("--setcover-candidates", sc->candidates, "Set cover benchmark: candidates (default 10000)");
  // --tour: the ETSP order on TSPLIB and the tour methods on random waypoints (tour_bench.cpp).
  auto tour = std::make_shared<TourBenchOptions>();
  auto tour_on = std::make_shared<bool>(false);
  auto* tour_flag = sub->add_flag("--tour", *tour_on,
                                  "Run the tour benchmark instead: ETSP on TSPLIB vs the optima, tour methods on 1000 "
                                  "random waypoints");
  sub->add_option("--tsplib", tour->tsplib_dir,
                  "Tour benchmark: folder of .tsp files and optima.txt (default: the shared data's)");
  sub->add_option("--tour-waypoints", tour->waypoints, "Tour benchmark: random waypoints (default 1000)");
  // --planners: the library's two fleet partitioners (planners_bench.cpp).
  auto pl = std::make_shared<PlannersBenchOptions>();
  auto pl_on = std::make_shared<bool>(false);
  auto* pl_flag = sub->add_flag("--planners", *pl_on,
                                "Run the planner benchmark instead: the two fleet partitioners by tour and trajectory makespan "
                                "(ratios, medians)");
  sub->add_option("--planners-seeds", pl->seeds, "Planner benchmark: random scenes per kind (default 5)");
  // --trajectory [MESH]: Algorithm 2 on random waypoints over a mesh (trajectory_bench.cpp).
  auto traj = std::make_shared<TrajectoryBenchOptions>();
  auto* traj_flag = sub->add_option("--trajectory", traj->mesh,
                                    "Run the trajectory benchmark instead: SOM + LIO through 100 random waypoints over MESH "
                                    "(default meshes/city_small.obj)")
                        ->expected(0, 1);
  sub->add_option("--trajectory-waypoints", traj->waypoints, "Trajectory benchmark: random waypoints (default 100)");
  // --revisit: the revisit kernel against a plain video audit (revisit_bench.cpp).
  auto rv = std::make_shared<RevisitBenchOptions>();
  auto rv_on = std::make_shared<bool>(false);
  auto* rv_flag = sub->add_flag("--revisit", *rv_on,
                                "Run the revisit benchmark instead: 1M samples, 3 aircraft x 500 positions x 3 periods, "
                                "against a plain video audit");
  // --frustum: oblique frustum cameras on a 3D surface target (frustum_bench.cpp).
  auto fr = std::make_shared<FrustumBenchOptions>();
  auto* fr_flag = sub->add_option("--frustum", fr->mesh,
                                  "Run the frustum benchmark instead: MESH (default meshes/city_small.obj) as a 3D surface "
                                  "target, oblique frustum cameras")
                      ->expected(0, 1);
  sub->add_option("--frustum-cameras", fr->cameras, "Frustum benchmark: cameras (default 400)");
  sub->add_option("--frustum-resolution", fr->resolution_m, "Frustum benchmark: surface sample spacing, m (default 0.5)");
  // --recon: a survey audited with and without reconstructability (recon_bench.cpp).
  auto re = std::make_shared<ReconBenchOptions>();
  auto* re_flag = sub->add_option("--recon", re->mesh,
                                  "Run the reconstructability benchmark instead: a nadir survey at 80/70 % overlap over MESH "
                                  "(default meshes/city_small.obj) audited with and without --reconstructability")
                      ->expected(0, 1);
  sub->add_option("--recon-resolution", re->resolution_m, "Reconstructability benchmark: raster cell, m (default: the audit's)");
  sub->add_option("--recon-agl", re->agl_m, "Reconstructability benchmark: survey height, m (default 60)");
  // --reach: the unreachable-vs-missed test against bare Embree (reach_bench.cpp).
  auto rh = std::make_shared<ReachBenchOptions>();
  auto* rh_flag = sub->add_option("--reach", rh->mesh,
                                  "Run the reachability benchmark instead: the unreachable-vs-missed hemisphere test over every "
                                  "raster cell of MESH (default meshes/city_small.obj) against bare Embree on the same rays")
                      ->expected(0, 1);
  sub->add_option("--reach-resolution", rh->resolution_m, "Reachability benchmark: raster cell, m (default: the audit's)");
  sub->add_option("--reach-rays", rh->rays, "Reachability benchmark: directions per sample (default 64)");
  // --tiles: a tiled raster audit against the untiled one (tiles_bench.cpp).
  auto ti = std::make_shared<TilesBenchOptions>();
  auto ti_on = std::make_shared<bool>(false);
  auto* ti_flag = sub->add_flag("--tiles", *ti_on,
                                "Run the tiling benchmark instead: a 4M-sample city audit traced in about 16 tiles against the "
                                "untiled audit (time, peak memory)");
  sub->add_option("--tiles-samples", ti->samples_millions, "Tiling benchmark: target samples, millions (default 4)");
  sub->add_option("--tile-rows", ti->tile_rows, "Tiling benchmark: rows per tile (default: about 16 tiles)");
  // --scale: a city-scale audit through the CLI on MPI ranks and threads (scale_bench.cpp).
  auto sl = std::make_shared<ScaleBenchOptions>();
  auto sl_on = std::make_shared<bool>(false);
  auto pm = std::make_shared<PlanMemoryBenchOptions>();
  auto pm_on = std::make_shared<bool>(false);
  auto* pm_flag =
      sub->add_flag("--plan-memory", *pm_on,
                    "Run the plan-memory benchmark instead: peak RSS per waypoint of CLI audits of a waypoint CSV and a "
                    "KML LineString (20k and 200k waypoints)");
  sub->add_option("--plan-memory-small", pm->small, "Plan-memory benchmark: waypoints of the smaller plan (default 20000)");
  sub->add_option("--plan-memory-large", pm->large, "Plan-memory benchmark: waypoints of the larger plan (default 200000)");
  auto* sl_flag = sub->add_flag("--scale", *sl_on,
                                "Run the city-scale benchmark instead: 10M triangles over 4 km2, a 0.25 m target (64M samples), "
                                "2000 cameras, on 1 and 2 MPI ranks and 1 and 2 threads (several minutes)");
  sub->add_option("--scale-triangles", sl->triangles, "Scale benchmark: city triangles (default 10000000)");
  sub->add_option("--scale-resolution", sl->resolution_m, "Scale benchmark: target cell, m (default 0.25)");
  sub->add_option("--scale-cameras", sl->cameras, "Scale benchmark: cameras (default 2000)");
  sub->add_flag("!--scale-no-mpi", sl->mpi, "Scale benchmark: one process only (no mpirun)");
  // --photos: the photos' metadata read isolated and in-process (photos_bench.cpp).
  auto ph = std::make_shared<PhotosBenchOptions>();
  auto ph_on = std::make_shared<bool>(false);
  auto* ph_flag = sub->add_flag("--photos", *ph_on,
                                "Run the photo metadata benchmark instead: 2000 geotagged JPEGs written, their EXIF/XMP read "
                                "(isolated, and in-process)");
  sub->add_option("--photos-count", ph->photos, "Photo benchmark: photos (default 2000)");
  // --batch: many plans through one `vantage batch` against one audit process each (batch_bench.cpp).
  auto ba = std::make_shared<BatchBenchOptions>();
  auto ba_on = std::make_shared<bool>(false);
  auto* ba_flag =
      sub->add_flag("--batch", *ba_on, "Run the batch benchmark instead: plans through vantage batch against separate audits");
  sub->add_option("--batch-plans", ba->plans, "Batch benchmark: plans (default 20)");
  sub->add_option("--batch-waypoints", ba->waypoints, "Batch benchmark: waypoints per plan (default 8)");
  sub->add_option("--batch-triangles", ba->triangles, "Batch benchmark: triangles of the generated city (default 2000000)");
  sub->add_option("--batch-threads", ba->threads, "Batch benchmark: --threads of both (default 0 = all cores)");
  // --sight [MESH]: line of sight and return to home along a plan against its audit (sight_bench.cpp).
  auto si = std::make_shared<SightBenchOptions>();
  auto* si_flag =
      sub->add_option("--sight", si->mesh,
                      "Run the line-of-sight benchmark instead: LOS, Fresnel and return to home along a plan at a 1 m "
                      "step against its audit (default meshes/city_small.obj with its plan)")
          ->expected(0, 1);
  sub->add_option("--sight-plan", si->plan, "Line-of-sight benchmark: waypoints CSV (default meshes/city_small.waypoints.csv)");
  sub->add_option("--sight-step", si->step_m, "Line-of-sight benchmark: step along the legs, m (default 1)");
  sub->callback([opt, dem, dem_flag, optb, opt_flag, sc, sc_on, sc_flag, tour, tour_on, tour_flag, traj, traj_flag, repeats_flag,
                 rv, rv_on, rv_flag, fr, fr_flag, ti, ti_on, ti_flag, sl, sl_on, sl_flag, ph, ph_on, ph_flag, si, si_flag, pm,
                 pm_flag, pl, pl_flag, ba, ba_flag, re, re_flag, rh, rh_flag]() {
    const int modes = (dem_flag->count() > 0) + (opt_flag->count() > 0) + (sc_flag->count() > 0) + (tour_flag->count() > 0) +
                      (traj_flag->count() > 0) + (rv_flag->count() > 0) + (fr_flag->count() > 0) + (ti_flag->count() > 0) +
                      (sl_flag->count() > 0) + (ph_flag->count() > 0) + (si_flag->count() > 0) + (pm_flag->count() > 0) +
                      (pl_flag->count() > 0) + (ba_flag->count() > 0) + (re_flag->count() > 0) + (rh_flag->count() > 0);
    if (modes > 1)
      throw_usage_error(
          "bench: choose one of --dem, --optimize, --setcover, --tour, --trajectory, --revisit, --frustum, --tiles, --scale, "
          "--photos, --sight, --plan-memory, --planners, --batch, --recon, --reach");
    if (rh_flag->count() > 0) {
      if (repeats_flag->count() > 0) rh->repeats = opt->repeats;
      rh->json = opt->json;
      run_reach_bench(*rh);
    } else if (re_flag->count() > 0) {
      if (repeats_flag->count() > 0) re->repeats = opt->repeats;
      re->json = opt->json;
      run_recon_bench(*re);
    } else if (ba_flag->count() > 0) {
      if (repeats_flag->count() > 0) ba->repeats = opt->repeats;
      run_batch_bench(*ba);
    } else if (pl_flag->count() > 0) {
      if (repeats_flag->count() > 0) pl->repeats = opt->repeats;
      if (pl->seeds < 1) throw_usage_error("--planners-seeds must be at least 1");
      pl->json = opt->json;
      run_planners_bench(*pl);
    } else if (ph_flag->count() > 0) {
      if (repeats_flag->count() > 0) ph->repeats = opt->repeats;
      if (ph->photos < 1) throw_usage_error("--photos-count must be at least 1");
      run_photos_bench(*ph);
    } else if (si_flag->count() > 0) {
      if (repeats_flag->count() > 0) si->repeats = opt->repeats;
      run_sight_bench(*si);
    } else if (pm_flag->count() > 0) {
      run_plan_memory_bench(*pm);
    } else if (sl_flag->count() > 0) {
      run_scale_bench(*sl);
    } else if (ti_flag->count() > 0) {
      if (repeats_flag->count() > 0) ti->repeats = opt->repeats;
      run_tiles_bench(*ti);
    } else if (fr_flag->count() > 0) {
      if (repeats_flag->count() > 0) fr->repeats = opt->repeats;
      fr->json = opt->json;
      run_frustum_bench(*fr);
    } else if (rv_flag->count() > 0) {
      if (repeats_flag->count() > 0) rv->repeats = opt->repeats;
      run_revisit_bench(*rv);
    } else if (traj_flag->count() > 0) {
      if (repeats_flag->count() > 0) traj->repeats = opt->repeats;  // else its own default, 3
      run_trajectory_bench(*traj);
    } else if (tour_flag->count() > 0) {
      if (repeats_flag->count() > 0) tour->repeats = opt->repeats;  // else its own default, 3
      tour->json = opt->json;
      run_tour_bench(*tour);
    } else if (sc_flag->count() > 0) {
      run_setcover_bench(*sc);
    } else if (opt_flag->count() > 0) {
      optb->repeats = opt->repeats;
      run_optimize_bench(*optb);
    } else if (dem_flag->count() > 0) {
      dem->repeats = opt->repeats;
      dem->json = opt->json;
      run_dem_bench(*dem);
    } else {
      run_kernel_bench(*opt);
    }
  });
}

}  // namespace vantage::bench
