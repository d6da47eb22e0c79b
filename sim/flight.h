#pragma once
/// @file
/// One flight, built once and stepped: a fixed model (the resolved scenario,
/// its world and what follows from them) apart from the changing data
/// (vehicle state, sensors, estimator and controller state, the trace), and
/// a physics step in named stages that read like the block diagram:
///
///   sample sensors -> estimate -> guidance (track) -> attitude -> height ->
///   mix -> record -> check contact -> advance -> check divergence
///
/// Per physics step k (t = k dt, dt = 1 / vehicle.integration_rate_hz):
///   - SampleSensors: each sensor due at t samples the true state (each from
///     its own stream "sensors.<name>") into its delay line (latency exact to
///     one step); the samples whose latency has passed are delivered.
///   - On a delivered IMU sample: Estimate (prediction, then the aid sources
///     delivered this step: barometer, GNSS, magnetometer, range), Guidance
///     (the track controller's attitude setpoint), Attitude (torque), Height
///     (setpoint generator and height controller: collective thrust) and Mix
///     (the allocator's rotor commands, held until the next IMU sample).
///     Without an IMU sample the delivered aid sources are fused alone.
///   - Record: the trace sample of the step (truth clearance and terrain,
///     sensor, estimate and command values): its metrics columns always,
///     the whole sample when the flight keeps its trace (FlightRecording) or
///     streams its steps (FlightOptions::step_sink, which then receives it).
///   - CheckContact: the collision box against the exact world (crashed),
///     the last step (completed), the flyable region (left_world).
///   - Advance: ground effect heights, wind, RK4 over dt.
///   - CheckDivergence: non-finite or runaway state (diverged).
///
/// The attitude and track loops fly on the estimator's navigation estimate or
/// on the truth (Flight::loop_feedback(), decided when the flight is built);
/// the height loop flies on the estimator's HeightEstimate.
///
/// A rig flight (FlightRig, FlightMode::kRig) takes the same steps with the
/// loops closed as a test rig closes them: Estimate hands the height loop the
/// true height, vertical velocity and vertical acceleration instead of
/// running the estimator, Guidance holds level attitude, Attitude flies on
/// the true attitude and body rates, and Height runs the rig's controller on
/// the rig's constant setpoint. The rig starts in level hover at rest,
/// trimmed: the hover thrust and the rotor speeds carry m g including ground
/// effect at the start height.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <limits>
#include <memory>

#include "gnc/attitude_controller.h"
#include "gnc/control_allocator.h"
#include "gnc/gnc_config.h"
#include "gnc/height_controller.h"
#include "gnc/height_setpoint_generator.h"
#include "gnc/state_estimator.h"
#include "gnc/track_controller.h"
#include "results/flight_metrics.h"
#include "results/flight_trace.h"
#include "sim/divergence_monitor.h"
#include "sim/flight_deadline.h"
#include "sim/flight_summary.h"
#include "sim/flight_truth.h"
#include "sim/flight_world.h"
#include "sim/scenario_spec.h"
#include "sim/world_extent.h"
#include "vehicle/barometer.h"
#include "vehicle/gnss.h"
#include "vehicle/imu.h"
#include "vehicle/magnetometer.h"
#include "vehicle/quadrotor_dynamics.h"
#include "vehicle/rangefinder.h"
#include "vehicle/sample_delay.h"
#include "vehicle/vehicle_state.h"
#include "vehicle/wind_model.h"

namespace ridgeline::sim {

/// What the attitude and track loops fly on.
enum class LoopFeedback {
  kTruth,     ///< True attitude and position, gyro rates: the paper's ideal flight controller.
  kEstimate,  ///< The estimator's navigation estimate (an estimator that has one: nav_ekf).
  kExact,     ///< True attitude, position and body rates, no sensor in any loop (a rig flight).
};

/// How a flight's loops are closed.
enum class FlightMode {
  kMission,  ///< The scenario's mission: its GNC on its sensors, along its track.
  kRig,      ///< A test rig (FlightRig): one height controller on the truth, level attitude hold.
};

/// A flight flown as a test rig instead of the scenario's mission (gain
/// tuning on the vehicle): the scenario gives the vehicle, the world, the
/// sensors (sampled, not fed back), the attitude gains, the mixer and the
/// start (mission start point at set_clearance_m above the surface).
struct FlightRig {
  /// Builds the controller under test from the flight's thrust limits
  /// (hover thrust trimmed for ground effect at the start height).
  std::function<std::unique_ptr<gnc::HeightController>(const gnc::ThrustLimits&)> make_height_controller;
  /// The constant setpoint the controller holds, in the controller's own
  /// unit (height above ground [m]; vertical velocity [m/s] for a velocity loop).
  double setpoint = 0.0;
};

/// What the Record stage keeps of each step.
enum class FlightRecording {
  kMetrics,  ///< Only the columns the metrics read (results::MetricsSeries): a campaign flight.
  kTrace,    ///< Those and the full trace sample, Euler angles included (fly --trace, report --worst).
};

/// The fixed part of a flight: what the scenario, the seed and the world
/// resolve to before the first step. Refers to `scenario` and `world`, which
/// must outlive it.
struct FlightModel {
  /// @param scenario a valid scenario (CampaignSpec validated it).
  FlightModel(const ScenarioSpec& scenario, const FlightSeed& seed, const FlightWorld& world,
              FlightMode mode = FlightMode::kMission);

  const ScenarioSpec& scenario;
  const FlightWorld& world;
  FlightSeed seed;
  FlightMode mode;
  double dt_s;                               ///< Physics step [s].
  vehicle::QuadrotorDynamics dynamics;       ///< The vehicle's step at dt_s.
  long steps;                                ///< Last step index: round(duration / dt) [-].
  gnc::ThrustLimits thrust_limits;           ///< Hover (a rig: trimmed for ground effect), minimum and maximum
                                             ///< collective thrust [N].
  gnc::Track track;                          ///< The mission's straight track from its start [m, rad, m/s].
  Eigen::Vector3d collision_half_extents_m;  ///< The vehicle's collision box [m].
  FlyableRegion flyable;                     ///< Where the truth and the rangefinder's map agree.
};

/// The five sensors of the vehicle, each with the delay line of its latency,
/// and the latest sample each has delivered.
struct SensorSuite {
  SensorSuite(const ScenarioSpec& scenario, const FlightSeed& seed);

  vehicle::Imu imu;
  vehicle::Rangefinder rangefinder;
  vehicle::Barometer barometer;
  vehicle::Magnetometer magnetometer;
  vehicle::Gnss gnss;
  vehicle::SampleDelay<vehicle::ImuSample> imu_delay;
  vehicle::SampleDelay<vehicle::RangeSample> range_delay;
  vehicle::SampleDelay<vehicle::BarometerSample> barometer_delay;
  vehicle::SampleDelay<vehicle::MagnetometerSample> magnetometer_delay;
  vehicle::SampleDelay<vehicle::GnssSample> gnss_delay;
  vehicle::RangeSample range;                       ///< Latest delivered range sample.
  vehicle::BarometerSample barometer_sample;        ///< Latest delivered barometer sample.
  vehicle::MagnetometerSample magnetometer_sample;  ///< Latest delivered magnetometer sample.
  vehicle::GnssSample gnss_fix;                     ///< Latest delivered GNSS fix.
  vehicle::ImuSample imu_sample;                    ///< IMU sample delivered this step (valid when imu_delivered).
  // Whether each sensor delivered a sample in the current step.
  bool imu_delivered = false;
  bool range_delivered = false;
  bool barometer_delivered = false;
  bool magnetometer_delivered = false;
  bool gnss_delivered = false;
};

/// The changing part of a flight.
struct FlightData {
  /// `rig` is the rig of a FlightMode::kRig model, else null.
  FlightData(const FlightModel& model, const FlightRig* rig);

  long step = 0;                  ///< Index of the next step to take [-].
  vehicle::VehicleState state;    ///< True vehicle state at the current step.
  vehicle::VehicleInputs inputs;  ///< Rotor commands, wind and ground effect heights.
  SensorSuite sensors;
  vehicle::WindModel wind;
  std::unique_ptr<gnc::StateEstimator> estimator;
  std::unique_ptr<gnc::HeightController> height_controller;
  gnc::HeightSetpointGenerator setpoint_generator;
  gnc::AttitudeController attitude_controller;
  gnc::TrackController track_controller;
  gnc::ControlAllocator allocator;
  FlightTruth truth;
  DivergenceMonitor divergence;
  // Values carried from one stage or one IMU sample to the next.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();        ///< True attitude of the step.
  Eigen::Matrix3d flown_rotation = Eigen::Matrix3d::Identity();  ///< Attitude the estimator and height loop use.
  double imu_dt_s = 0.0;                                         ///< Time since the previous IMU sample [s].
  double last_imu_time_s = 0.0;
  bool have_imu = false;
  Eigen::Quaterniond attitude_setpoint = Eigen::Quaterniond::Identity();
  Eigen::Vector3d torque_n_m = Eigen::Vector3d::Zero();
  double height_setpoint_m = 0.0;
  gnc::HeightEstimate exact_height;  ///< The truth the height loop of a rig flight flies on (Estimate).
  gnc::HeightCommand height_command;
  bool allocation_saturated = false;
  results::TraceSample sample;    ///< The step's trace sample (Record).
  results::MetricsSeries series;  ///< What the metrics read, every step so far.
  /// Least signed 3D distance of the collision box to the world so far [m] (+inf before any was computed).
  double min_signed_distance_m = std::numeric_limits<double>::infinity();
  results::FlightTrace trace;  ///< Every trace sample so far (FlightRecording::kTrace only).
  FlightSummary summary;       ///< Outcome so far; metrics once finished.
  bool ended = false;          ///< A check ended the flight.
};

/// One flight of a scenario. Build it, Step() it (or RunUntil a time), read
/// model() and data() between steps, Finish() it for the summary; flying it
/// to the end gives the same summary and trace as FlyFlight, bit for bit.
class Flight {
 public:
  /// `scenario` (valid) and `world` (built for this scenario and seed) must
  /// outlive the flight. `recording` says whether the full trace is kept;
  /// the metrics are the same either way, bit for bit.
  Flight(const ScenarioSpec& scenario, const FlightSeed& seed, const FlightWorld& world,
         const FlightOptions& options = {}, FlightRecording recording = FlightRecording::kMetrics);
  /// A rig flight (FlightMode::kRig) of the scenario's vehicle in `world`.
  /// @throws std::invalid_argument when the rig has no controller factory or its factory returns null.
  Flight(const ScenarioSpec& scenario, const FlightSeed& seed, const FlightWorld& world, const FlightRig& rig,
         const FlightOptions& options = {}, FlightRecording recording = FlightRecording::kMetrics);
  Flight(const Flight&) = delete;
  Flight& operator=(const Flight&) = delete;

  /// Takes one physics step, all stages. Returns false once the flight has
  /// ended (and does nothing then).
  /// @throws FlightDeadlineExceeded, FlightStopped (FlightOptions), checked every
  ///         FlightDeadline::kCheckEverySteps steps.
  bool Step();
  /// Steps while the flight runs and its time is below `time_s` [s]; returns
  /// false once the flight has ended.
  bool RunUntil(double time_s);
  /// Flies to the end, computes the metrics and returns the summary. When
  /// `trace` is not null it receives the recorded trace (moved out; empty
  /// unless the flight records FlightRecording::kTrace).
  FlightSummary Finish(results::FlightTrace* trace = nullptr);

  bool ended() const { return data_.ended; }
  /// Simulation time of the next step [s].
  double time_s() const { return static_cast<double>(data_.step) * model_.dt_s; }
  const FlightModel& model() const { return model_; }
  const FlightData& data() const { return data_; }
  /// What the attitude and track loops fly on.
  LoopFeedback loop_feedback() const { return loop_feedback_; }

 private:
  Flight(const ScenarioSpec& scenario, const FlightSeed& seed, const FlightWorld& world, const FlightRig* rig,
         const FlightOptions& options, FlightRecording recording);
  void SampleSensors();
  void Estimate();
  void Guidance();
  void Attitude();
  void Height();
  void Mix();
  void FuseAids();
  void Record();
  void CheckContact();
  void Advance();
  void CheckDivergence();

  FlightModel model_;
  FlightData data_;
  FlightDeadline deadline_;
  FlightRecording recording_;
  FlightStepSink* step_sink_;
  LoopFeedback loop_feedback_;
  const gnc::NavigationEstimate* navigation_;  ///< The estimator's, when loop_feedback_ is kEstimate.
  double rig_setpoint_ = 0.0;                  ///< FlightRig::setpoint of a rig flight.
};

}  // namespace ridgeline::sim
