#!/usr/bin/env bash
# Tries every bad input of docs/reliability.md ("Inputs") against a real
# `ridgeline` binary and prints the table: command, input, the exact message
# printed, the exit code. Paths in the messages are relative to a scratch
# directory, so the table is the same on every machine.
#
# Usage: scripts/bad_inputs.sh [RIDGELINE] > table.md
#        (default build/release/ridgeline; needs python3; the disk-full and
#        permission rows need root or user namespaces, else they say so)
set -uo pipefail
source_dir=$(cd "$(dirname "$0")/.." && pwd)
ridgeline=$(realpath "${1:-$source_dir/build/release/ridgeline}")
scratch=$(mktemp -d /tmp/ridgeline_bad_inputs.XXXXXX)
trap 'chmod -R u+w "$scratch" 2>/dev/null; rm -rf "$scratch"' EXIT
cd "$scratch"
cp "$source_dir/tests/campaigns/data/small_campaign.json" small.json
cp "$source_dir/tests/campaigns/data/headings.csv" headings.csv
cp "$source_dir/tests/campaigns/data/bad_json.json" bad_json.json
echo '[{"name": "crash rate <= 50%", "metric": "crash", "statistic": "rate", "comparison": "<=", "threshold": 0.5, "confidence": 0.9}]' >gates.json

# spec NAME PYTHON: writes NAME.json = small.json edited by the Python statement on `d`.
spec() {
  python3 - "$1" "$2" <<'EOF'
import json, sys
d = json.load(open("small.json"))
exec(sys.argv[2])
json.dump(d, open(sys.argv[1] + ".json", "w"), indent=1)
EOF
}

rows=0
# row CATEGORY INPUT COMMAND...: runs COMMAND, prints one table row.
row() {
  local category=$1 input=$2
  shift 2
  local output code=0
  # One run: its stderr on failure, else its last line of output.
  "$@" > "$scratch/.row-out" 2> "$scratch/.row-err" || code=$?
  if [ "$code" -eq 0 ]; then
    output=$(cat "$scratch/.row-out" "$scratch/.row-err" | sed '/^$/d' | tail -1)
  else
    output=$(cat "$scratch/.row-err")
  fi
  # The message: stderr without the usage text, lines joined, pipes escaped.
  local message
  message=$(printf '%s\n' "$output" | sed '/^usage: ridgeline/,$d' | sed '/^$/d' | head -4 | sed 's/|/\\|/g' |
            awk 'NR > 1 { printf " <br> " } { printf "%s", $0 }')
  message=${message//$scratch\//}
  local shown=${*//$ridgeline/ridgeline}
  shown=${shown//$scratch\//}
  printf '| %s | %s | `%s` | %s | %s |\n' "$category" "$input" "$shown" "${message:-(nothing printed)}" "$code"
  rows=$((rows + 1))
}

echo "| what | input | command | message printed | exit |"
echo "|---|---|---|---|---|"

# --- Specs -------------------------------------------------------------------
row spec "file does not exist" "$ridgeline" validate missing.json
row spec "not JSON" "$ridgeline" validate bad_json.json
spec unknown_field 'd["scenario"]["mission"]["duration"] = 4'
row spec 'unknown field `mission.duration`' "$ridgeline" validate unknown_field.json
spec wrong_type 'd["flights"] = "ten"'
row spec '`"flights": "ten"`' "$ridgeline" validate wrong_type.json
spec missing_field 'del d["scenario"]["mission"]["duration_s"]'
row spec 'no `mission.duration_s`' "$ridgeline" validate missing_field.json
spec negative_speed 'd["scenario"]["mission"]["speed_m_s"] = -1'
row spec '`speed_m_s` -1' "$ridgeline" validate negative_speed.json
spec bad_override 'd["variants"]["pid"]["gnc.height.controler"] = "pid"'
row spec "variant overrides a path that does not exist" "$ridgeline" validate bad_override.json

# --- Limits ------------------------------------------------------------------
spec many_flights 'd["flights"] = 10000001'
row limit "flights 10,000,001" "$ridgeline" validate many_flights.json
spec long_flight 'd["scenario"]["mission"]["duration_s"] = 3601'
row limit "duration 3601 s" "$ridgeline" validate long_flight.json
spec many_steps 'd["scenario"]["mission"]["duration_s"] = 3600; d["scenario"]["vehicle"] = {"integration_rate_hz": 20000}'
row limit "3600 s at 20 kHz" "$ridgeline" validate many_steps.json
spec fine_map 'd["scenario"]["world"]["x_range_m"] = [-150, 150]; d["scenario"]["world"]["octomap_resolution_m"] = 0.005'
row limit "5 mm voxels over 300 m x 6 m" "$ridgeline" validate fine_map.json
spec fine_terrain 'd["scenario"]["world"].update({"x_range_m": [-2, 1000], "y_range_m": [-50, 50], "octomap_resolution_m": 1.0, "terrain": {"resolution_m": 0.01}})'
row limit "1 cm terrain over 1 km x 100 m" "$ridgeline" validate fine_terrain.json
spec wide_world 'd["scenario"]["world"].update({"x_range_m": [-2, 30000], "octomap_resolution_m": 1.0})'
row limit "corridor 30 km long" "$ridgeline" validate wide_world.json
spec many_rays 'd["scenario"]["sensors"] = {"rangefinder": {"beam_ring_rays": 17}}'
row limit "17 cone rays per sample" "$ridgeline" validate many_rays.json
spec many_boxes 'd["scenario"]["world"]["boxes"] = [{"center_xy_m": [3, 0], "size_m": [0.2, 0.2, 0.2]}] * 10001'
row limit "10,001 boxes" "$ridgeline" validate many_boxes.json
spec many_obstacles 'd["scenario"]["world"].update({"x_range_m": [-2, 19998], "octomap_resolution_m": 1.0, "terrain": {"resolution_m": 10.0}, "random_obstacles": [{"kind": "box", "per_100m": 600}]})'
row limit "600 random boxes per 100 m over 20 km" "$ridgeline" validate many_obstacles.json
spec many_variants 'd["variants"] = {"v%d" % i: {} for i in range(257)}'
row limit "257 variants" "$ridgeline" validate many_variants.json
python3 -c "
import json; d = json.load(open('small.json')); s = json.dumps(d)
open('huge.json', 'w').write(s + ' ' * (16 << 20))"
row limit "spec file of 16 MiB + 1 KiB" "$ridgeline" validate huge.json
python3 -c "open('rows.csv', 'w').write('heading_deg\n' + '0.0\n' * 1000001)"
spec csv_rows 'd["dispersions"]["mission.heading_deg"]["file"] = "rows.csv"'
row limit "dispersion CSV of 1,000,001 rows" "$ridgeline" validate csv_rows.json

# --- Input files (DEM, .bt, CSV) ------------------------------------------------
# dem NAME SLOPE: an ESRI ASCII grid over x in [-5, 15], y in [-5, 7] (covers small.json's corridor).
dem() {
  python3 -c "
import sys
rows = ['ncols 20', 'nrows 12', 'xllcorner -5', 'yllcorner -5', 'cellsize 1', 'NODATA_value -9999']
rows += [' '.join(str($2 * c) for c in range(20)) for r in range(12)]
open('$1', 'w').write('\n'.join(rows) + '\n')"
}
mkdir -p specs elsewhere
dem specs/dem.asc 0.01
cp headings.csv specs/headings.csv
spec specs/dem_campaign 'd["scenario"]["world"]["terrain"] = {"dem_file": "dem.asc"}; d["flights"] = 2'
spec dem_missing 'd["scenario"]["world"]["terrain"] = {"dem_file": "absent.asc"}'
row input "DEM does not exist" "$ridgeline" run dem_missing.json --out dem_out --no-progress
dem dem_cut.asc 0.01 && python3 -c "t = open('dem_cut.asc').read(); open('dem_cut.asc', 'w').write(t[:len(t) // 2])"
spec dem_truncated 'd["scenario"]["world"]["terrain"] = {"dem_file": "dem_cut.asc"}'
row input "DEM cut in half" "$ridgeline" fly dem_truncated.json --variant pid
mkdir -p dem_dir.asc
spec dem_directory 'd["scenario"]["world"]["terrain"] = {"dem_file": "dem_dir.asc"}'
row input "DEM is a directory" "$ridgeline" world dem_directory.json --out dem_world
dem dem_geo.asc 0.01
echo 'GEOGCS["WGS 84",DATUM["WGS_1984",SPHEROID["WGS 84",6378137,298.257223563]],PRIMEM["Greenwich",0],UNIT["degree",0.0174532925199433]]' >dem_geo.prj
spec dem_geographic 'd["scenario"]["world"]["terrain"] = {"dem_file": "dem_geo.asc"}'
row input "DEM in a geographic CRS" "$ridgeline" validate dem_geographic.json
"$ridgeline" world small.json --out bt_world >/dev/null 2>&1
python3 -c "t = open('bt_world/map.bt', 'rb').read(); open('scan_cut.bt', 'wb').write(t[:len(t) // 2])"
spec bt_truncated 'd["scenario"]["world"]["terrain"] = {"octomap_file": "scan_cut.bt"}'
row input ".bt cut in half" "$ridgeline" run bt_truncated.json --out bt_out --no-progress
spec bt_missing 'd["scenario"]["world"]["terrain"] = {"octomap_file": "absent.bt"}'
row input ".bt does not exist" "$ridgeline" validate bt_missing.json
spec csv_missing 'd["dispersions"]["mission.heading_deg"]["file"] = "absent.csv"'
row input "CSV does not exist" "$ridgeline" run csv_missing.json --out csv_out --no-progress
printf 'index,heading_deg\n0,1.5\n1,' >cut.csv
spec csv_truncated 'd["dispersions"]["mission.heading_deg"]["file"] = "cut.csv"'
row input "CSV cut inside a row" "$ridgeline" validate csv_truncated.json
row input "spec named from another directory (relative DEM, CSV)" bash -c "cd elsewhere && '$ridgeline' run ../specs/dem_campaign.json --out ../dem_camp --no-progress"
row input "replay and report from another directory" bash -c "cd / && '$ridgeline' replay '$scratch/dem_camp' --variant pid --flight 1 && '$ridgeline' report '$scratch/dem_camp' --worst 1"
cp -a dem_camp dem_resume && rm dem_resume/flights/pid/000001.json && rm dem_resume/summary.json
"$ridgeline" run specs/dem_campaign.json --out dem_shard0 --shard 0/2 --no-progress >/dev/null 2>&1
dem specs/dem.asc 0.03
"$ridgeline" run specs/dem_campaign.json --out dem_shard1 --shard 1/2 --no-progress >/dev/null 2>&1
"$ridgeline" run specs/dem_campaign.json --out dem_camp2 --no-progress >/dev/null 2>&1
row input "DEM changed, then --resume" "$ridgeline" run specs/dem_campaign.json --out dem_resume --resume --no-progress
row input "DEM changed, then replay" "$ridgeline" replay dem_camp --variant pid --flight 0
row input "DEM changed between shards, merge" "$ridgeline" merge dem_shard0 dem_shard1 --out dem_merged
row input "DEM changed between runs, compare" "$ridgeline" compare dem_camp dem_camp2
mv specs/dem.asc specs/dem_moved.asc
row input "DEM removed, then report" "$ridgeline" report dem_camp --worst 1
mv specs/dem_moved.asc specs/dem.asc
# Every flight's drawn DEM misses the corridor: each flight is an infrastructure error.
dem specs/dem_small.asc 0.01 && sed -i 's/^ncols 20/ncols 4/; s/^nrows 12/nrows 3/' specs/dem_small.asc
python3 -c "
lines = open('specs/dem_small.asc').read().split('\n')[:6] + [' '.join(['0'] * 4)] * 3
open('specs/dem_small.asc', 'w').write('\n'.join(lines) + '\n')"
spec specs/dem_errored 'd["scenario"]["world"]["terrain"] = {"dem_file": "dem.asc"}; d["flights"] = 3; d["dispersions"]["world.terrain.dem_file"] = {"kind": "choice", "values": ["dem_small.asc"]}'
row evidence "every flight an infrastructure error" "$ridgeline" run specs/dem_errored.json --out errored --no-progress
row evidence "gate on that campaign" "$ridgeline" gate errored --gates gates.json

# --- Names used in paths -----------------------------------------------------
spec escape_variant 'd["variants"]["../x"] = {}'
row path 'variant `"../x"`' "$ridgeline" validate escape_variant.json
spec absolute_variant 'd["variants"]["/etc"] = {}'
row path 'variant `"/etc"`' "$ridgeline" validate absolute_variant.json
spec separator_variant 'd["variants"]["a/b"] = {}'
row path 'variant `"a/b"`' "$ridgeline" validate separator_variant.json
spec nul_variant 'd["variants"]["a\u0000b"] = {}'
row path 'variant `"a\u0000b"` (NUL)' "$ridgeline" validate nul_variant.json
spec dotdot_name 'd["name"] = ".."'
row path 'campaign name `".."`' "$ridgeline" validate dotdot_name.json

# --- Hostile JSON (results/json_input.h) -----------------------------------------
python3 -c 'print("{\"flights\": " + "[" * 100000 + "]" * 100000 + "}")' >deep.json
row json "spec nested 100,000 levels" "$ridgeline" validate deep.json
python3 -c 'print("{\"flights\": \"" + "x" * 1000000 + "\"}")' >long_value.json
row json "a 1 MB string where a number belongs" "$ridgeline" validate long_value.json
python3 -c 'print("[" * 100000 + "]" * 100000)' >deep_gates.json

# --- Outputs -----------------------------------------------------------------
"$ridgeline" run small.json --out camp --flights 3 --threads 2 --no-progress >/dev/null
row output "run into a campaign directory" "$ridgeline" run small.json --out camp --flights 3 --no-progress
row output "--resume with --force" "$ridgeline" run small.json --out camp --resume --force
row output "resume with other --flights" "$ridgeline" run small.json --out camp --flights 4 --resume --no-progress
mkdir -p notes && echo keep >notes/mine.txt
row output "world into a non-empty directory" "$ridgeline" world small.json --out notes
row output "merge into a non-empty directory" "$ridgeline" merge camp --out notes
row output "report into a non-empty directory" "$ridgeline" report camp --out notes --worst 0
echo keep >trace.csv
row output "fly --trace onto an existing file" "$ridgeline" fly small.json --variant pid --trace trace.csv
echo keep >junit.xml
row output "gate --junit onto an existing file" "$ridgeline" gate camp --gates gates.json --junit junit.xml
row output "compare --json onto an existing file" "$ridgeline" compare camp --json trace.csv

# --- Checksums ---------------------------------------------------------------
tamper() {  # tamper DIR PYTHON: edits DIR/<file> JSON in place (checksum left as it was)
  python3 - "$1" "$2" <<'EOF'
import json, sys
path = sys.argv[1]
d = json.load(open(path))
exec(sys.argv[2])
json.dump(d, open(path, "w"), indent=2)
EOF
}
cp -a camp t1 && tamper t1/flights/pid/000001.json 'd["result"]["min_clearance_m"] = 9.0'
row checksum "a record's clearance edited" "$ridgeline" gate t1 --gates gates.json
cp -a camp t2 && tamper t2/manifest.json 'd["seed"] = 43'
row checksum "the manifest's seed edited" "$ridgeline" compare t2
cp -a camp t3 && tamper t3/flights/cascade/000000.json 'del d["record_checksum"]'
row checksum "a record without checksum" "$ridgeline" report t3 --out t3_report
cp -a camp t4 && cp t4/flights/pid/000000.json t4/flights/pid/000002.json
row checksum "record 0 copied over record 2" "$ridgeline" gate t4 --gates gates.json
cp -a camp t5 && head -c 300 camp/flights/pid/000002.json >t5/flights/pid/000002.json
row checksum "a record cut short" "$ridgeline" replay t5 --variant pid --flight 2
cp -a camp t6 && head -c 200 camp/manifest.json >t6/manifest.json
row checksum "a manifest cut short" "$ridgeline" merge t6 --out t6_merged
row json "gates file nested 100,000 levels" "$ridgeline" gate camp --gates deep_gates.json
cp -a camp t7 && cp deep_gates.json t7/flights/pid/000001.json
row json "record nested 100,000 levels" "$ridgeline" gate t7 --gates gates.json
cp -a camp t8 && cp deep_gates.json t8/manifest.json
row json "manifest nested 100,000 levels" "$ridgeline" report t8 --out t8_report

# --- One writer per directory (campaigns/directory_lock.h) -------------------------
cp -a camp busy
setsid flock --exclusive --nonblock busy/.ridgeline.lock sh -c 'echo 4242 > "$0"; exec sleep 60' busy/.ridgeline.lock &
holder=$!
for _ in $(seq 100); do [ -s busy/.ridgeline.lock ] && break; sleep 0.05; done
row lock "a directory held by another process (pid 4242 written by flock(1))" "$ridgeline" run small.json --out busy --flights 3 --resume --no-progress
row lock "the same for merge" "$ridgeline" merge camp --out busy --force
kill -9 -- -$holder 2>/dev/null; wait $holder 2>/dev/null  # flock and its sleep: one process group
row lock "its holder killed (SIGKILL), lock file left" "$ridgeline" run small.json --out busy --flights 3 --resume --no-progress

# --- Usage -------------------------------------------------------------------
row usage "--threads 0" "$ridgeline" run small.json --out u --threads 0
row usage "--shard 3/2" "$ridgeline" run small.json --out u --shard 3/2
row usage "unknown option" "$ridgeline" gate camp --gate gates.json
row usage "a value option followed by an option" "$ridgeline" run small.json --out --force
row usage "a switch given a value" "$ridgeline" fly small.json --variant pid --json=yes

# --- Permissions and disk full -------------------------------------------------
as_user=()
if [ "$(id -u)" -eq 0 ]; then as_user=(setpriv --reuid=65534 --regid=65534 --clear-groups --); fi
chmod 755 "$scratch"
mkdir -p locked && chmod 555 locked
row permission "output under a read-only directory" "${as_user[@]}" "$ridgeline" run small.json --out locked/out --flights 2 --no-progress
cp -a camp ro_camp && chmod a-w ro_camp
row permission "gate writes into a read-only campaign" "${as_user[@]}" "$ridgeline" gate ro_camp --gates gates.json
dem dem_locked.asc 0.01 && chmod 000 dem_locked.asc
spec dem_locked 'd["scenario"]["world"]["terrain"] = {"dem_file": "dem_locked.asc"}'
row permission "DEM of mode 000" "${as_user[@]}" "$ridgeline" validate dem_locked.json
chmod u+w ro_camp
cat >full.sh <<EOF
mkdir -p disk && mount -t tmpfs -o size=48k tmpfs disk || exit 99
"$ridgeline" run small.json --out disk/out --flights 20 --threads 2 --no-progress; code=\$?
umount disk; exit \$code
EOF
if unshare -m --propagation private true 2>/dev/null; then
  row "disk full" "tmpfs of 48 KiB" unshare -m --propagation private bash full.sh
else
  row "disk full" "ulimit -f 1 (no tmpfs here)" bash -c "ulimit -f 1; exec '$ridgeline' run small.json --out fsize --flights 20 --no-progress"
fi
echo
echo "($rows bad inputs tried with $("$ridgeline" version))"
