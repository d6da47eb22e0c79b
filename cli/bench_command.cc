/// @file
/// `ridgeline bench`: whole-flight and whole-campaign throughput of a
/// benchmark spec (default benchmarks/specs/bench_corridor.json), measured
/// side by side in one process, with the bare dynamics step as the baseline.
/// docs/performance.md quotes its figures.

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "campaigns/campaign_runner.h"
#include "campaigns/campaign_spec.h"
#include "campaigns/record_store.h"
#include "cli/command_line.h"
#include "cli/commands.h"
#include "core/random_stream.h"
#include "results/flight_record.h"
#include "sim/flight_simulation.h"
#include "sim/flight_world.h"
#include "vehicle/quadrotor_dynamics.h"
#include "world/occupancy_map.h"

#ifndef RIDGELINE_BENCH_SCAN
#define RIDGELINE_BENCH_SCAN "campaigns/specs/data/yard_scan.bt"
#endif

#ifndef RIDGELINE_BENCH_SPEC
#define RIDGELINE_BENCH_SPEC "benchmarks/specs/bench_corridor.json"
#endif

namespace ridgeline::cli {
namespace {
namespace fs = std::filesystem;

double ProcessCpuSeconds() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Wall and process CPU time of a block.
struct Stopwatch {
  double wall0 = WallSeconds();
  double cpu0 = ProcessCpuSeconds();
  double wall() const { return WallSeconds() - wall0; }
  double cpu() const { return ProcessCpuSeconds() - cpu0; }
};

/// Seconds per bare dynamics step (motor lag, rotor wrench, RK4 rigid body) of `model` in hover.
double BareStepSeconds(const vehicle::VehicleModel& model, long steps, double* cpu_s) {
  vehicle::VehicleState state;
  state.position_m = Eigen::Vector3d(0.0, 0.0, 2.0);
  state.motor_speed_rad_s.fill(model.HoverMotorSpeed());
  vehicle::VehicleInputs inputs;
  inputs.motor_speed_command_rad_s = state.motor_speed_rad_s;
  inputs.motor_speed_command_rad_s[0] *= 1.001;  // a slow spin-up so the state keeps changing
  const vehicle::QuadrotorDynamics dynamics(model);
  const Stopwatch watch;
  for (long k = 0; k < steps; ++k) dynamics.Step(inputs, &state);
  *cpu_s = watch.cpu() / static_cast<double>(steps);
  if (!state.position_m.allFinite()) throw std::runtime_error("bench: the bare dynamics step diverged");
  return watch.wall() / static_cast<double>(steps);
}

/// Rangefinder rays over the scan `path` (origins in its box up to 5 m above
/// it, beams up to 30 degrees off nadir), timed through the map's voxel query
/// and through stock OcTree::castRay, in alternating blocks of the same rays.
nlohmann::json ScanRayFigures(const std::string& path, int rays) {
  const std::unique_ptr<world::OccupancyMap> map = world::OccupancyMap::FromFile(path);
  const std::array<double, 3>& low = map->summary().metric_min_m;
  const std::array<double, 3>& high = map->summary().metric_max_m;
  RandomStream stream(1, 0, "bench.scan_rays");
  std::vector<world::Ray> batch(static_cast<std::size_t>(rays));
  for (world::Ray& ray : batch) {
    ray.origin_m = Eigen::Vector3d(stream.Uniform(low[0], high[0]), stream.Uniform(low[1], high[1]),
                                   stream.Uniform(low[2], high[2] + 5.0));
    const double tilt = (M_PI / 6.0) * stream.Uniform();
    const double azimuth = 2.0 * M_PI * stream.Uniform();
    ray.direction =
        Eigen::Vector3d(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), -std::cos(tilt));
  }
  double ours_cpu = 0.0;
  double stock_cpu = 0.0;
  long within_voxel = 0;
  double checksum = 0.0;
  constexpr std::size_t kBlock = 1000;
  for (std::size_t first = 0; first < batch.size(); first += kBlock) {
    const std::size_t last = std::min(batch.size(), first + kBlock);
    std::vector<world::RayHit> ours(last - first);
    // cppcheck-suppress unassignedVariable ; the constructor reads the clocks
    const Stopwatch ours_watch;
    for (std::size_t n = first; n < last; ++n) ours[n - first] = map->CastRay(batch[n]);
    ours_cpu += ours_watch.cpu();
    // cppcheck-suppress unassignedVariable ; the constructor reads the clocks
    const Stopwatch stock_watch;
    for (std::size_t n = first; n < last; ++n) {
      const world::RayHit stock = map->CastRayStock(batch[n]);
      const world::RayHit& mine = ours[n - first];
      within_voxel += (stock.hit == mine.hit &&
                       (!stock.hit || std::abs(stock.range_m - mine.range_m) <= map->summary().resolution_m))
                          ? 1
                          : 0;
      checksum += stock.hit ? stock.range_m : 0.0;
    }
    stock_cpu += stock_watch.cpu();
  }
  return {{"file", path},
          {"rays", rays},
          {"voxel_m", map->summary().resolution_m},
          {"voxel_query_cpu_ns", 1e9 * ours_cpu / rays},
          {"stock_castray_cpu_ns", 1e9 * stock_cpu / rays},
          {"stock_to_voxel_query", stock_cpu / ours_cpu},
          {"rays_within_one_voxel", within_voxel},
          {"stock_range_sum_m", checksum}};
}

long PeakResidentKiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

/// A real-size DEM, written to `directory` as float32 raw cells with a GDAL
/// VRT header, side x side cells: projected, cells of 1 m in UTM zone 32N
/// (EPSG:32632, the size of a 1 m national-survey tile) with its lower-left
/// corner at (300000, 5150000); geographic, cells of 1 arc-second in
/// EPSG:4326 (an SRTM 1 arc-second tile) with its north-west cell centred
/// on 47 N, 6 E. Heights are a sum of hills and ridges along the columns
/// and rows (200-320 m).
std::string WriteDemTile(const fs::path& directory, int side, bool geographic) {
  fs::create_directories(directory);
  const fs::path raw = directory / "dem.f32";
  std::vector<float> across(static_cast<std::size_t>(side));
  for (int c = 0; c < side; ++c) {
    across[static_cast<std::size_t>(c)] = static_cast<float>(30.0 * std::sin(c / 310.0) + 4.0 * std::sin(c / 23.0));
  }
  std::FILE* file = std::fopen(raw.c_str(), "wb");
  if (file == nullptr) throw std::runtime_error("bench: cannot write " + raw.string());
  std::vector<float> row(static_cast<std::size_t>(side));
  for (int r = 0; r < side; ++r) {
    const double base = 260.0 + 25.0 * std::cos(r / 170.0) + 3.0 * std::sin(r / 17.0);
    for (int c = 0; c < side; ++c) {
      row[static_cast<std::size_t>(c)] = static_cast<float>(base) + across[static_cast<std::size_t>(c)];
    }
    if (std::fwrite(row.data(), sizeof(float), row.size(), file) != row.size()) {
      std::fclose(file);
      throw std::runtime_error("bench: cannot write " + raw.string());
    }
  }
  if (std::fclose(file) != 0) throw std::runtime_error("bench: cannot write " + raw.string());
  const fs::path vrt = directory / "dem.vrt";
  std::ofstream header(vrt);
  header << "<VRTDataset rasterXSize=\"" << side << "\" rasterYSize=\"" << side << "\">\n" << std::setprecision(17);
  if (geographic) {
    constexpr double kCell = 1.0 / 3600.0;
    header << "  <SRS>EPSG:4326</SRS>\n  <GeoTransform>" << 6.0 - 0.5 * kCell << ", " << kCell << ", 0, "
           << 47.0 + 0.5 * kCell << ", 0, " << -kCell << "</GeoTransform>\n";
  } else {
    header << "  <SRS>EPSG:32632</SRS>\n  <GeoTransform>300000, 1, 0, " << 5150000 + side << ", 0, -1</GeoTransform>\n";
  }
  header << "  <VRTRasterBand dataType=\"Float32\" band=\"1\" subClass=\"VRTRawRasterBand\">\n"
         << "    <SourceFilename relativetoVRT=\"1\">dem.f32</SourceFilename>\n"
         << "    <ImageOffset>0</ImageOffset><PixelOffset>4</PixelOffset><LineOffset>" << 4 * side
         << "</LineOffset>\n    <ByteOrder>LSB</ByteOrder>\n  </VRTRasterBand>\n</VRTDataset>\n";
  if (!header) throw std::runtime_error("bench: cannot write " + vrt.string());
  header.close();
  // Dated a minute back, as a DEM on disk is (a layer read from a file
  // modified just now is not kept: world/dem_raster.h).
  for (const fs::path& written : {raw, vrt}) {
    fs::last_write_time(written, fs::file_time_type::clock::now() - std::chrono::minutes(1));
  }
  return vrt.string();
}

/// A flight along x across a real-size DEM with its world built over the
/// mission's reach (terrain 0.1 m, voxels 5 cm, reach 5 m): the world build's
/// wall and CPU time and the peak memory of the process that built it, then
/// the flight itself. `turned_deg` turns the world frame over the DEM
/// (terrain.dem_rotation_deg), so the track runs across it at that angle.
/// Each case runs in a child process of its own, so its peak is its own.
nlohmann::json DemCorridorFigures(const fs::path& scratch, bool smoke, bool geographic, double turned_deg = 0.0) {
  const int side = geographic ? (smoke ? 601 : 3601) : (smoke ? 1100 : 10100);
  const double length = smoke ? 1000.0 : 10000.0;
  const fs::path directory = scratch / (geographic ? "dem-geographic" : "dem-projected");
  const std::string dem = WriteDemTile(directory, side, geographic);
  sim::ScenarioSpec scenario;
  world::WorldSpec& world = scenario.world;
  const double half = 0.5 * length + 100.0;
  world.x_range_m = Eigen::Vector2d(-half, half);
  world.y_range_m = Eigen::Vector2d(-half, half);
  world.ceiling_m = 400.0;
  world.octomap_resolution_m = 0.05;
  world.terrain.resolution_m = 0.1;
  world.terrain.dem_file = dem;
  if (geographic) {
    const double centre = (0.5 * side - 0.5) / 3600.0;  // degrees from the first cell's centre
    world.terrain.dem_origin_lat_lon_deg = {47.0 - centre, 6.0 + centre};
  } else {
    world.terrain.dem_origin_xy = Eigen::Vector2d(300000.0 + 0.5 * side, 5150000.0 + 0.5 * side);
  }
  world.terrain.dem_rotation_deg = turned_deg;
  world.build = world::WorldBuild::kMissionReach;
  world.reach_m = 5.0;
  scenario.mission.start_xy_m = Eigen::Vector2d(-0.5 * length, 0.0);
  scenario.mission.heading_deg = 0.0;
  scenario.mission.speed_m_s = 5.0;
  scenario.mission.duration_s = length / 5.0;
  const FieldErrors errors = scenario.Validate();
  if (!errors.empty())
    throw std::runtime_error("bench: DEM corridor: " + errors.front().path + ": " + errors.front().message);
  int pipe_ends[2];
  if (::pipe(pipe_ends) != 0) throw std::runtime_error("bench: DEM corridor: cannot create a pipe");
  const pid_t child = ::fork();
  if (child < 0) throw std::runtime_error("bench: DEM corridor: cannot fork");
  if (child == 0) {
    ::close(pipe_ends[0]);
    nlohmann::json figures;
    try {
      const sim::FlightSeed seed{1, 0};
      // cppcheck-suppress unassignedVariable ; the constructor reads the clocks
      const Stopwatch build_watch;
      const sim::FlightWorld flight_world(scenario, seed);
      const double build_wall = build_watch.wall();
      const double build_cpu = build_watch.cpu();
      const long build_peak = PeakResidentKiB();
      // cppcheck-suppress unassignedVariable ; the constructor reads the clocks
      const Stopwatch fly_watch;
      const sim::FlightSummary summary = sim::FlyFlight(scenario, seed, flight_world);
      const double flight_wall = fly_watch.wall();
      // The same world again in this process: its DEM layer is the kept one.
      // cppcheck-suppress unassignedVariable ; the constructor reads the clocks
      const Stopwatch again_watch;
      const sim::FlightWorld again(scenario, seed);
      const double again_wall = again_watch.wall();
      const world::HeightGrid& grid = flight_world.geometry->terrain;
      figures = {{"built_nodes", grid.heights().size()},
                 {"built_x_m", grid.max_xy_m().x() - grid.origin_xy_m().x()},
                 {"built_y_m", grid.max_xy_m().y() - grid.origin_xy_m().y()},
                 {"world_build_s", build_wall},
                 {"world_build_cpu_s", build_cpu},
                 {"world_build_peak_resident_mib", static_cast<double>(build_peak) / 1024.0},
                 {"flight_outcome", std::string(results::OutcomeName(summary.outcome))},
                 {"flown_s", summary.flown_s},
                 {"flight_s", flight_wall},
                 {"world_build_again_s", again_wall}};
      if (again.geometry->terrain.heights() != grid.heights()) figures = {{"error", "the world built again differs"}};
    } catch (const std::exception& error) {
      figures = {{"error", error.what()}};
    }
    const std::string text = figures.dump();
    std::size_t written = 0;
    while (written < text.size()) {
      const ssize_t n = ::write(pipe_ends[1], text.data() + written, text.size() - written);
      if (n <= 0) break;
      written += static_cast<std::size_t>(n);
    }
    ::_exit(written == text.size() ? 0 : 1);
  }
  ::close(pipe_ends[1]);
  std::string text;
  char buffer[4096];
  for (ssize_t n = 0; (n = ::read(pipe_ends[0], buffer, sizeof buffer)) > 0;)
    text.append(buffer, static_cast<std::size_t>(n));
  ::close(pipe_ends[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  std::error_code ignored;
  fs::remove_all(directory, ignored);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || text.empty()) {
    throw std::runtime_error("bench: DEM corridor: the measuring process failed");
  }
  nlohmann::json figures = nlohmann::json::parse(text);
  if (figures.contains("error"))
    throw std::runtime_error("bench: DEM corridor: " + figures["error"].get<std::string>());
  figures["dem"] =
      geographic ? "1 arc-second EPSG:4326 raster, " + std::to_string(side) + " x " + std::to_string(side) + " cells"
                 : "1 m UTM raster, " + std::to_string(side) + " x " + std::to_string(side) + " cells";
  figures["track_m"] = length;
  figures["track_over_dem_deg"] = turned_deg;
  return figures;
}

}  // namespace

namespace {

constexpr OptionSpec kBenchOptions[] = {
    {"spec", "FILE", "benchmark spec (default benchmarks/specs/bench_corridor.json)"},
    {"variant", "V", "variant to time (default: the first)"},
    {"flights", "N", "whole flights timed [-] in [1, 1000] (default 5; 1 with --smoke)"},
    {"campaign-flights", "N", "flights of the 1- and 2-thread campaigns [-] (default 100; 2 with --smoke)"},
    {"scan", "FILE", "OctoMap .bt scan for the ray-query figures (default: the shipped yard scan)"},
    {"smoke", nullptr, "a quick run that checks the benchmark works (figures not meaningful)"},
    {"json", nullptr, "print JSON"},
};

}  // namespace

const CommandSpec kBenchSpec{
    "bench", "[options]", "Whole-flight, scan ray query and 1- and 2-thread campaign throughput (docs/performance.md).",
    kBenchOptions, "ridgeline bench --smoke"};

int BenchCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, kBenchSpec);
  if (!line.positionals().empty()) throw UsageError("bench takes no positional arguments (use --spec FILE)");
  const bool smoke = line.Has("smoke");
  const std::string spec_path = line.Value("spec").value_or(RIDGELINE_BENCH_SPEC);
  const int flights = static_cast<int>(line.Integer("flights", smoke ? 1 : 5, 1, 1000));
  const int campaign_flights = static_cast<int>(line.Integer("campaign-flights", smoke ? 2 : 100, 1, 10000000));
  const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(spec_path);
  const campaigns::VariantSpec* variant =
      line.Value("variant") ? spec.FindVariant(*line.Value("variant")) : &spec.variants[0];
  if (variant == nullptr) throw UsageError("unknown variant \"" + *line.Value("variant") + "\"");

  nlohmann::json report;
  report["spec"] = spec_path;
  report["variant"] = variant->name;
  report["smoke"] = smoke;
  const fs::path scratch = fs::temp_directory_path() / ("ridgeline-bench-" + std::to_string(::getpid()));
  report["dem_corridor"] = DemCorridorFigures(scratch, smoke, false);
  report["dem_corridor_geographic"] = DemCorridorFigures(scratch, smoke, true);
  report["dem_corridor_diagonal"] = DemCorridorFigures(scratch, smoke, false, 45.0);

  // Whole flights: world build and flight timed apart, flights 0..N-1.
  double build_wall = 0.0, build_cpu = 0.0, fly_wall = 0.0, fly_cpu = 0.0, flown = 0.0;
  long steps = 0;
  vehicle::VehicleModel model;
  for (int index = 0; index < flights; ++index) {
    const campaigns::FlightSetup setup =
        campaigns::PrepareFlight(spec, *variant, index, campaigns::DrawParameters(spec, index));
    if (!setup.problems.empty()) throw campaigns::SpecError(setup.problems);
    model = setup.scenario.vehicle;
    const sim::FlightSeed seed{spec.seed, static_cast<std::uint64_t>(index)};
    // cppcheck-suppress unassignedVariable ; the constructor reads the clocks
    const Stopwatch build_watch;
    const sim::FlightWorld world(setup.scenario, seed);
    build_wall += build_watch.wall();
    build_cpu += build_watch.cpu();
    // cppcheck-suppress unassignedVariable ; the constructor reads the clocks
    const Stopwatch fly_watch;
    const sim::FlightSummary summary = sim::FlyFlight(setup.scenario, seed, world);
    fly_wall += fly_watch.wall();
    fly_cpu += fly_watch.cpu();
    flown += summary.flown_s;
    steps += std::lround(summary.flown_s / model.TimeStep()) + 1;
  }
  double bare_cpu = 0.0;
  const double bare_wall = BareStepSeconds(model, smoke ? 1000 : 1000000, &bare_cpu);
  const double step_cpu = fly_cpu / static_cast<double>(steps);
  report["flight"] = {{"flights", flights},
                      {"flown_s", flown},
                      {"physics_steps", steps},
                      {"world_build_s", build_wall / flights},
                      {"world_build_cpu_s", build_cpu / flights},
                      {"flight_s", fly_wall / flights},
                      {"flight_cpu_s", fly_cpu / flights},
                      {"real_time_factor", flown / fly_wall},
                      {"real_time_factor_cpu", flown / fly_cpu},
                      {"real_time_factor_with_world_build_cpu", flown / (fly_cpu + build_cpu)},
                      {"full_stack_step_cpu_us", 1e6 * step_cpu},
                      {"bare_dynamics_step_cpu_us", 1e6 * bare_cpu},
                      {"bare_dynamics_step_us", 1e6 * bare_wall},
                      {"full_stack_to_bare_step", step_cpu / bare_cpu},
                      {"bare_dynamics_steps_per_s", 1.0 / bare_cpu}};

  report["scan_rays"] = ScanRayFigures(line.Value("scan").value_or(RIDGELINE_BENCH_SCAN), smoke ? 1000 : 200000);

  // Whole campaigns through `run`'s engine at 1 and 2 threads, side by side.
  nlohmann::json campaign = nlohmann::json::object();
  std::vector<std::string> records[2];
  double wall[2] = {0.0, 0.0};
  for (int threads = 1; threads <= 2; ++threads) {
    campaigns::RunOptions options;
    options.output_directory = (scratch / ("threads-" + std::to_string(threads))).string();
    options.threads = threads;
    options.flights = campaign_flights;
    options.variants = {variant->name};
    options.force = true;
    const Stopwatch watch;
    const campaigns::CampaignRunSummary run = campaigns::RunCampaign(spec, options);
    wall[threads - 1] = watch.wall();
    const double cpu = watch.cpu();
    const campaigns::RecordStore store(options.output_directory);
    for (int flight = 0; flight < campaign_flights; ++flight) {
      const std::optional<results::FlightRecord> record = store.Read(variant->name, flight);
      records[threads - 1].push_back(record ? record->ToJson().dump() : std::string());
    }
    campaign[std::to_string(threads) + "_threads"] = {
        {"flights", run.flights_flown},
        {"crashed", run.crashed},
        {"wall_s", wall[threads - 1]},
        {"cpu_s", cpu},
        {"flights_per_s", run.flights_flown / wall[threads - 1]},
        {"seconds_per_10000_flights", 10000.0 * wall[threads - 1] / run.flights_flown}};
  }
  std::error_code ignored;
  fs::remove_all(scratch, ignored);
  campaign["speedup_2_over_1"] = wall[0] / wall[1];
  campaign["records_identical"] = records[0] == records[1];
  campaign["peak_resident_mib"] = static_cast<double>(PeakResidentKiB()) / 1024.0;
  report["campaign"] = campaign;

  if (line.Has("json")) {
    std::cout << report.dump(2) << "\n";
  } else {
    const nlohmann::json& f = report["flight"];
    std::cout << std::setprecision(4) << "spec " << spec_path << ", variant " << variant->name << "\n"
              << "whole flight (" << flights << " x " << flown / flights << " s): " << f["flight_cpu_s"].get<double>()
              << " s CPU per flight, " << f["real_time_factor_cpu"].get<double>() << "x real time ("
              << f["real_time_factor_with_world_build_cpu"].get<double>() << "x with the world build of "
              << 1e3 * f["world_build_cpu_s"].get<double>() << " ms)\n"
              << "full-stack step " << f["full_stack_step_cpu_us"].get<double>() << " us, bare dynamics step "
              << f["bare_dynamics_step_cpu_us"].get<double>() << " us (ratio "
              << f["full_stack_to_bare_step"].get<double>() << ")\n";
    for (const char* key : {"1_threads", "2_threads"}) {
      const nlohmann::json& c = campaign[key];
      std::cout << "campaign, " << key << ": " << c["flights"].get<int>() << " flights in " << c["wall_s"].get<double>()
                << " s (" << c["seconds_per_10000_flights"].get<double>() << " s per 10,000 flights)\n";
    }
    const nlohmann::json& r = report["scan_rays"];
    std::cout << "scan rays (" << r["rays"].get<int>() << " over " << r["file"].get<std::string>() << "): voxel query "
              << r["voxel_query_cpu_ns"].get<double>() << " ns, stock castRay "
              << r["stock_castray_cpu_ns"].get<double>() << " ns (ratio " << r["stock_to_voxel_query"].get<double>()
              << "); " << r["rays_within_one_voxel"].get<long>() << " rays within one voxel\n";
    for (const char* key : {"dem_corridor", "dem_corridor_geographic", "dem_corridor_diagonal"}) {
      const nlohmann::json& d = report[key];
      std::cout << "DEM corridor (" << d["dem"].get<std::string>() << ", " << d["track_m"].get<double>()
                << " m track at " << d["track_over_dem_deg"].get<double>() << " deg): world of "
                << d["built_x_m"].get<double>() << " x " << d["built_y_m"].get<double>() << " m built in "
                << d["world_build_s"].get<double>() << " s (again in the same process "
                << d["world_build_again_s"].get<double>() << " s), peak memory "
                << d["world_build_peak_resident_mib"].get<double>() << " MiB; flight "
                << d["flight_outcome"].get<std::string>() << " in " << d["flight_s"].get<double>() << " s\n";
    }
    std::cout << "2 threads / 1 thread: " << campaign["speedup_2_over_1"].get<double>()
              << "x; records identical: " << (campaign["records_identical"].get<bool>() ? "yes" : "NO")
              << "; peak memory " << campaign["peak_resident_mib"].get<double>() << " MiB\n";
  }
  return campaign["records_identical"].get<bool>() ? 0 : kExitInternal;
}

}  // namespace ridgeline::cli
