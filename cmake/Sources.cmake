# Explicit source lists, one block per module (lowest first, as in STYLE.md).
set(VANTAGE_SOURCES
  # core
  src/core/error.cpp
  src/core/parallel.cpp
  # geometry
  src/geometry/triangle_mesh.cpp
  src/geometry/polygon.cpp
  src/geometry/height_field.cpp
  src/geometry/procedural.cpp
  src/geometry/triangulation.cpp
  src/geometry/extrude.cpp
  # io
  src/io/atomic_file.cpp
  src/io/obj_writer.cpp
  src/io/mesh.cpp
  src/io/dem.cpp
  src/io/obj_reader.cpp
  src/io/geojson_polygon.cpp
  src/io/area_geojson.cpp
  src/io/input_text.cpp
  src/io/georeference.cpp
  src/io/georeference_sidecar.cpp
  # io/flight_plan: one file per mission format, the dispatcher and the altitude resolution
  src/io/flight_plan/flight_plan.cpp
  src/io/flight_plan/mavlink.cpp
  src/io/flight_plan/zip.cpp
  src/io/flight_plan/qgc.cpp
  src/io/flight_plan/wpl.cpp
  src/io/flight_plan/kml.cpp
  src/io/flight_plan/dji_wpml.cpp
  src/io/flight_plan/litchi.cpp
  src/io/flight_plan/local_csv.cpp
  src/io/flight_plan/resolve.cpp
  src/io/staged_directory.cpp
  src/io/gdal_raster.cpp
  src/io/obstacles.cpp
  src/io/tsplib.cpp
  # camera
  src/camera/cone.cpp
  # scene
  src/scene/scene.cpp
  src/scene/leg_clearance.cpp
  # site
  src/site/site.cpp
  src/site/plan_source.cpp
  src/site/footprint_scene.cpp
  # coverage
  src/coverage/target.cpp
  src/coverage/sampling.cpp
  src/coverage/visibility.cpp
  src/coverage/metrics.cpp
  src/coverage/trajectory.cpp
  src/coverage/audit.cpp
  # optimize
  src/optimize/altitude_params.cpp
  src/optimize/altitude_constraints.cpp
  src/optimize/incremental_coverage.cpp
  src/optimize/altitude_optimizer.cpp
  src/optimize/plan_evaluation.cpp
  src/optimize/delaunay.cpp
  src/optimize/baselines.cpp
  src/optimize/altitude_study.cpp
  # plan
  src/plan/lattice.cpp
  src/plan/art_gallery.cpp
  src/plan/set_cover.cpp
  src/plan/candidates.cpp
  src/plan/vantage_sets.cpp
  src/plan/fill_gaps.cpp
  src/plan/tour_order.cpp
  src/plan/waypoint_generator.cpp
  src/plan/waypoint_planning.cpp
  # plan/tour: the fixed-wing tour (paper Sec. 2.2.2)
  src/plan/tour/dubins.cpp
  src/plan/tour/etsp.cpp
  src/plan/tour/headings.cpp
  src/plan/tour/tour.cpp
  src/plan/tour/spiral.cpp
  src/plan/tour/clusters.cpp
  src/plan/tour/csa.cpp
  src/plan/tour/ga.cpp
  src/plan/tour/plan_tour.cpp
  src/plan/tour/cluster_fleet.cpp
  # plan/trajectory: the multirotor trajectory (paper Sec. 3.2.2: Bézier chain, speed profile, SOM, LIO)
  src/plan/trajectory/bezier.cpp
  src/plan/trajectory/speed_profile.cpp
  # report
  src/report/coverage_json.cpp
  src/report/georaster.cpp
  src/report/html_report.cpp
  src/report/heatmap.cpp
  src/report/heatmap_render.cpp
  src/report/heatmap_labels.cpp
  src/report/json_file.cpp
  src/report/record_json.cpp
  src/report/camera_record.cpp
  src/report/text.cpp
  src/report/waypoints_json.cpp
  src/report/fill_gaps_json.cpp
  src/report/optimize_json.cpp
  src/report/audit_files.cpp
  src/report/optimize_files.cpp
  src/report/plan_files.cpp
  src/report/tour_json.cpp
  src/report/tour_files.cpp
)

set(VANTAGE_CLI_SOURCES
  apps/vantage/main.cpp
  apps/vantage/options.cpp
  apps/vantage/cmd_audit.cpp
  apps/vantage/cmd_optimize.cpp
  apps/vantage/cmd_report.cpp
  apps/vantage/cmd_mesh.cpp
  apps/vantage/cmd_mesh_extrude.cpp
  apps/vantage/cmd_plan.cpp
  apps/vantage/cmd_tour.cpp
  # the benchmarks (`vantage bench`)
  apps/bench/bench_command.cpp
  apps/bench/bench_support.cpp
  apps/bench/kernel_bench.cpp
  apps/bench/dem_bench.cpp
  apps/bench/optimize_bench.cpp
  apps/bench/setcover_bench.cpp
  apps/bench/tour_bench.cpp
)

set(VANTAGE_TEST_SOURCES
  tests/io/georeference_test.cpp
  tests/io/flight_plan_test.cpp
  tests/io/waypoints_csv_test.cpp
  tests/io/geojson_polygon_test.cpp
  tests/io/tsplib_test.cpp
  tests/core/layering_test.cpp
  tests/core/rng_test.cpp
  tests/geometry/polygon_test.cpp
  tests/io/mesh_test.cpp
  tests/scene/scene_test.cpp
  tests/scene/device_errors_test.cpp
  tests/scene/height_field_scene_test.cpp
  tests/io/dem_test.cpp
  tests/cli/dem_cli_test.cpp
  tests/scene/leg_clearance_test.cpp
  tests/coverage/visibility_test.cpp
  tests/cli/audit_cli_test.cpp
  tests/cli/plan_audit_cli_test.cpp
  tests/geometry/procedural_test.cpp
  tests/report/heatmap_test.cpp
  tests/geometry/extrude_test.cpp
  tests/geometry/delaunay_test.cpp
  tests/plan/lattice_test.cpp
  tests/plan/art_gallery_test.cpp
  tests/plan/set_cover_test.cpp
  tests/plan/vantage_sets_test.cpp
  tests/plan/tour_order_test.cpp
  tests/plan/dubins_test.cpp
  tests/plan/etsp_test.cpp
  tests/plan/headings_test.cpp
  tests/plan/tour_test.cpp
  tests/plan/cluster_fleet_test.cpp
  tests/plan/spiral_test.cpp
  tests/plan/clusters_test.cpp
  tests/plan/csa_test.cpp
  tests/plan/ga_test.cpp
  tests/plan/tour_methods_test.cpp
  tests/plan/neighbourhoods_test.cpp
  tests/plan/bezier_test.cpp
  tests/plan/speed_profile_test.cpp
  tests/cli/plan_cli_test.cpp
  tests/cli/tour_cli_test.cpp
  tests/optimize/altitude_constraints_test.cpp
  tests/optimize/altitude_optimizer_test.cpp
  tests/cli/optimize_cli_test.cpp
  tests/cli/site_cli_test.cpp
  tests/report/result_json_test.cpp
  tests/site/site_test.cpp
)
