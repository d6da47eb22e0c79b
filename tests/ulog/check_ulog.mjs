// Reads a Ridgeline ULog with @foxglove/ulog (an independent reader) and
// checks every topic against the CSV trace and the JSON dump of the raw
// Ridgeline values (world ENU, body FLU) of the same flight, mapping them to
// PX4's frames here (world NED, body FRD) on its own.
//   node tests/ulog/check_ulog.mjs FLIGHT.ulg FLIGHT.csv FLIGHT.json
// Prints "ulog check: N topics, M messages" and exits 0, or names the first
// mismatches and exits 1.
import { readFileSync } from "node:fs";
import { createRequire } from "node:module";

const require = createRequire(import.meta.url);
const { ULog, MessageType } = require("@foxglove/ulog");
const { FileReader } = require("@foxglove/ulog/node");

const [ulogPath, csvPath, jsonPath] = process.argv.slice(2);
const problems = [];
function fail(message) {
  if (problems.length < 20) problems.push(message);
}

const FLOAT = { rel: 1e-6, abs: 1e-6 };
const CSV = { rel: 1e-9, abs: 1e-12 };  // the CSV's 10 significant digits
function near(actual, expected, tol, what) {
  if (Number.isNaN(expected)) {
    if (!Number.isNaN(actual)) fail(`${what}: ${actual}, expected NaN`);
    return;
  }
  if (!(Math.abs(actual - expected) <= tol.abs + tol.rel * Math.abs(expected))) {
    fail(`${what}: ${actual}, expected ${expected}`);
  }
}
const f32 = (x) => Math.fround(x);

// Rotation matrix of a unit quaternion [w, x, y, z].
function matrix([w, x, y, z]) {
  return [
    [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
    [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
    [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
  ];
}
// The same rotation as body FRD -> world NED: rows swapped (E,N -> N,E) and
// negated (U -> D), columns y and z (L,U -> R,D) negated.
function frdNedMatrix(q) {
  const r = matrix(q);
  const rows = [r[1], r[0], r[2].map((v) => -v)];
  return rows.map((row) => [row[0], -row[1], -row[2]]);
}
function quaternionOf(r) {
  const w = Math.sqrt(Math.max(0, 1 + r[0][0] + r[1][1] + r[2][2])) / 2;
  const x = Math.sqrt(Math.max(0, 1 + r[0][0] - r[1][1] - r[2][2])) / 2;
  const y = Math.sqrt(Math.max(0, 1 - r[0][0] + r[1][1] - r[2][2])) / 2;
  const z = Math.sqrt(Math.max(0, 1 - r[0][0] - r[1][1] + r[2][2])) / 2;
  return [w, Math.sign(r[2][1] - r[1][2]) * x, Math.sign(r[0][2] - r[2][0]) * y, Math.sign(r[1][0] - r[0][1]) * z];
}
function nearQuaternion(actual, q, what) {
  const expected = quaternionOf(frdNedMatrix(q));
  const dot = actual.reduce((sum, v, i) => sum + v * expected[i], 0);
  if (!(Math.abs(Math.abs(dot) - 1) <= 1e-5)) fail(`${what}: q ${actual}, expected ${expected} (up to sign)`);
  if (!(actual[0] >= 0)) fail(`${what}: q ${actual} has w < 0`);
}
// Body FRD -> world NED from the CSV's Z-Y-X Euler angles (roll, pitch, yaw) of body FLU -> world ENU.
function quaternionFromEuler(roll, pitch, yaw) {
  const [cr, sr, cp, sp, cy, sy] = [roll, roll, pitch, pitch, yaw, yaw].map((a, i) => (i % 2 ? Math.sin(a / 2) : Math.cos(a / 2)));
  return [cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy];
}
const ned = ([e, n, u]) => [n, e, -u];
const frd = ([x, y, z]) => [x, -y, -z];

const lines = readFileSync(csvPath, "utf8").trim().split("\n");
const header = lines[0].split(",");
const rows = lines.slice(1).map((line) => {
  const values = line.split(",").map(Number);
  return Object.fromEntries(header.map((name, i) => [name, values[i]]));
});
const dump = JSON.parse(readFileSync(jsonPath, "utf8"));
const steps = dump.steps;
if (steps.length !== rows.length) fail(`JSON has ${steps.length} steps, CSV ${rows.length} rows`);

const ulog = new ULog(new FileReader(ulogPath));
await ulog.open();
const info = ulog.header.information;
if (info.get("sys_name") !== "Ridgeline") fail(`sys_name ${info.get("sys_name")}`);
if (info.get("ridgeline_flight") !== String(dump.flight)) fail(`ridgeline_flight ${info.get("ridgeline_flight")}`);
if (info.get("ridgeline_campaign_seed") !== String(dump.campaign_seed)) fail("ridgeline_campaign_seed");

const topics = new Map();
for (const definition of ulog.header.definitions.values()) {
  if (definition.fields[0]?.name !== "timestamp" || definition.fields[0]?.type !== "uint64_t") {
    fail(`${definition.name}: first field is not uint64_t timestamp`);
  }
}
let messages = 0;
for await (const message of ulog.readMessages()) {
  if (message.type !== MessageType.Data) continue;
  const name = ulog.subscriptions.get(message.msgId).name;
  if (!topics.has(name)) topics.set(name, []);
  topics.get(name).push(message.value);
  messages += 1;
}
const byTime = new Map(steps.map((step, i) => [Math.round(step.time_s * 1e6), i]));
function each(topic, everyStep, check) {
  const list = topics.get(topic) ?? [];
  if (list.length === 0) fail(`${topic}: no messages`);
  if (everyStep && list.length !== rows.length) fail(`${topic}: ${list.length} messages, ${rows.length} steps`);
  for (const value of list) {
    const i = byTime.get(Number(value.timestamp));
    if (i === undefined) {
      fail(`${topic}: timestamp ${value.timestamp} is no step's`);
      continue;
    }
    check(value, rows[i], steps[i], `${topic} at ${value.timestamp} us`);
  }
}

each("ridgeline_trace", true, (v, row, step, what) => {
  for (const [field, column] of [["time_s", "time_s"], ["x_m", "x_m"], ["y_m", "y_m"], ["z_m", "z_m"],
    ["roll_rad", "roll_rad"], ["pitch_rad", "pitch_rad"], ["yaw_rad", "yaw_rad"],
    ["vertical_velocity_m_s", "vertical_velocity_m_s"], ["clearance_true_m", "clearance_true_m"],
    ["terrain_height_m", "terrain_height_m"], ["range_measured_m", "range_measured_m"],
    ["height_estimate_m", "height_estimate_m"], ["vertical_velocity_estimate_m_s", "vertical_velocity_estimate_m_s"],
    ["height_setpoint_m", "height_setpoint_m"], ["vertical_velocity_setpoint_m_s", "vertical_velocity_setpoint_m_s"],
    ["thrust_command_n", "thrust_command_n"], ["clearance_3d_m", "clearance_3d_m"]]) {
    near(v[field], row[column], CSV, `${what} ${field}`);
  }
  for (let m = 0; m < 4; m++) near(v.motor_rad_s[m], row[`motor_${m + 1}_rad_s`], CSV, `${what} motor_rad_s[${m}]`);
  if (v.range_valid !== (row.range_valid === 1)) fail(`${what} range_valid`);
  if (v.motor_saturated !== (row.motor_saturated === 1)) fail(`${what} motor_saturated`);
});
each("vehicle_local_position_groundtruth", true, (v, row, step, what) => {
  const p = ned([row.x_m, row.y_m, row.z_m]);
  const vel = ned(step.velocity_m_s);
  ["x", "y", "z"].forEach((axis, k) => near(v[axis], f32(p[k]), FLOAT, `${what} ${axis}`));
  ["vx", "vy", "vz"].forEach((axis, k) => near(v[axis], f32(vel[k]), FLOAT, `${what} ${axis}`));
  near(v.vz, -row.vertical_velocity_m_s, FLOAT, `${what} vz (CSV)`);
  near(v.dist_bottom, row.clearance_true_m, FLOAT, `${what} dist_bottom`);
  near(v.heading, Math.PI / 2 - row.yaw_rad - 2 * Math.PI * Math.round((Math.PI / 2 - row.yaw_rad - v.heading) / (2 * Math.PI)), FLOAT, `${what} heading`);
});
each("vehicle_attitude_groundtruth", true, (v, row, step, what) => {
  nearQuaternion(v.q, step.attitude, what);
  nearQuaternion(v.q, quaternionFromEuler(row.roll_rad, row.pitch_rad, row.yaw_rad), `${what} (CSV Euler)`);
});
each("vehicle_attitude", true, (v, row, step, what) => nearQuaternion(v.q, step.flown_attitude, what));
each("vehicle_attitude_setpoint", true, (v, row, step, what) => {
  nearQuaternion(v.q_d, step.attitude_setpoint, what);
  near(v.thrust_body[2], f32(-step.collective_thrust_n / dump.max_thrust_n), FLOAT, `${what} thrust_body[2]`);
});
each("vehicle_local_position", true, (v, row, step, what) => {
  near(v.dist_bottom, row.height_estimate_m, FLOAT, `${what} dist_bottom`);
  near(v.vz, -row.vertical_velocity_estimate_m_s, FLOAT, `${what} vz`);
  if (v.dist_bottom_valid !== step.estimate[1]) fail(`${what} dist_bottom_valid`);
  near(v.z, step.estimate[6] ? -step.estimate[5] : NaN, FLOAT, `${what} z`);
  if (step.navigation) {
    const p = ned(step.navigation[0]);
    const vel = ned(step.navigation[1]);
    near(v.x, p[0], FLOAT, `${what} x`);
    near(v.y, p[1], FLOAT, `${what} y`);
    near(v.vx, vel[0], FLOAT, `${what} vx`);
    near(v.vy, vel[1], FLOAT, `${what} vy`);
  } else {
    for (const axis of ["x", "y", "vx", "vy", "heading"]) near(v[axis], NaN, FLOAT, `${what} ${axis}`);
  }
  if (v.xy_valid !== Boolean(step.navigation)) fail(`${what} xy_valid`);
});
each("vehicle_local_position_setpoint", true, (v, row, step, what) => {
  near(v.vz, -row.vertical_velocity_setpoint_m_s, FLOAT, `${what} vz`);
  near(v.vx, dump.track_speed_m_s * Math.sin(dump.track_heading_rad), FLOAT, `${what} vx`);
  near(v.vy, dump.track_speed_m_s * Math.cos(dump.track_heading_rad), FLOAT, `${what} vy`);
  near(v.thrust[2], f32(-step.collective_thrust_n / dump.max_thrust_n), FLOAT, `${what} thrust[2]`);
  near(v.x, NaN, FLOAT, `${what} x`);
});
const imuSteps = steps.filter((s) => s.imu).length;
each("sensor_combined", false, (v, row, step, what) => {
  if (!step.imu) return fail(`${what}: no IMU sample delivered at this step`);
  const gyro = frd(step.imu[0]);
  const accel = frd(step.imu[1]);
  for (let k = 0; k < 3; k++) {
    near(v.gyro_rad[k], f32(gyro[k]), FLOAT, `${what} gyro_rad[${k}]`);
    near(v.accelerometer_m_s2[k], f32(accel[k]), FLOAT, `${what} accelerometer_m_s2[${k}]`);
  }
  if (v.gyro_integral_dt !== Math.round(dump.imu_period_s * 1e6)) fail(`${what} gyro_integral_dt`);
});
if ((topics.get("sensor_combined") ?? []).length !== imuSteps) fail(`sensor_combined: not one message per IMU sample`);
const rangeSteps = steps.filter((s) => s.range).length;
each("distance_sensor", false, (v, row, step, what) => {
  if (!step.range) return fail(`${what}: no range sample delivered at this step`);
  near(v.current_distance, row.range_measured_m, FLOAT, `${what} current_distance`);
  near(v.current_distance, f32(step.range[0]), FLOAT, `${what} current_distance (JSON)`);
  if (v.signal_quality !== (row.range_valid === 1 ? 100 : 0)) fail(`${what} signal_quality`);
  near(v.min_distance, f32(dump.range_min_m), FLOAT, `${what} min_distance`);
  near(v.max_distance, f32(dump.range_max_m), FLOAT, `${what} max_distance`);
  if (v.orientation !== 25) fail(`${what} orientation`);
});
if ((topics.get("distance_sensor") ?? []).length !== rangeSteps) fail("distance_sensor: not one message per range sample");
each("actuator_outputs", true, (v, row, step, what) => {
  if (v.noutputs !== 4) fail(`${what} noutputs`);
  for (let m = 0; m < 16; m++) {
    near(v.output[m], m < 4 ? f32(step.motor_command_rad_s[m]) : NaN, FLOAT, `${what} output[${m}]`);
  }
});
each("actuator_motors", true, (v, row, step, what) => {
  for (let m = 0; m < 12; m++) {
    const ratio = m < 4 ? step.motor_command_rad_s[m] / dump.motor_speed_max_rad_s : NaN;
    near(v.control[m], ratio * ratio, FLOAT, `${what} control[${m}]`);
  }
});
each("ridgeline_height_estimate", true, (v, row, step, what) => {
  const [h, hValid, vz, az, variance, altitude, altitudeValid] = step.estimate;
  near(v.height_above_ground_m, h, FLOAT, `${what} height_above_ground_m`);
  near(v.vertical_velocity_m_s, vz, FLOAT, `${what} vertical_velocity_m_s`);
  near(v.vertical_acceleration_m_s2, az, FLOAT, `${what} vertical_acceleration_m_s2`);
  near(v.vertical_velocity_variance, variance, FLOAT, `${what} vertical_velocity_variance`);
  near(v.altitude_m, altitude, FLOAT, `${what} altitude_m`);
  if (v.height_valid !== hValid || v.altitude_valid !== altitudeValid) fail(`${what} validity flags`);
});

if (problems.length > 0) {
  console.log(`ulog check: ${problems.length}+ mismatches:\n  ${problems.join("\n  ")}`);
  process.exit(1);
}
console.log(`ulog check: ${topics.size} topics, ${messages} messages`);
