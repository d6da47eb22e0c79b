#!/usr/bin/env bash
# Disk full and permission errors during `ridgeline run` (docs/reliability.md,
# "Faults"): the run stops with a clear message naming the file and exit 73,
# leaves no half-written record, and after the space (or the permission) is
# given back `--resume` completes byte-identical to an uninterrupted run.
#
# Disk full: a 1-use tmpfs of a few pages in a private mount namespace
# (`unshare -m`, as root or with user namespaces); where that is impossible,
# a file-size limit (ulimit -f, RLIMIT_FSIZE: EFBIG instead of ENOSPC).
# Permissions: a read-only output directory, written by an unprivileged user
# (as root: `setpriv` to nobody, since root ignores the mode bits).
#
# Usage: disk_full_test.sh RIDGELINE SOURCE_DIR WORK_DIR
set -euo pipefail
ridgeline=$1
source_dir=$2
work=$3
spec="$source_dir/tests/campaigns/data/small_campaign.json"
flights=20
args=(--flights "$flights" --threads 2 --no-progress)

rm -rf "$work"
mkdir -p "$work"
chmod 755 "$work"
"$ridgeline" run "$spec" "${args[@]}" --out "$work/reference" >/dev/null

fail() { echo "FAIL: $*"; exit 1; }

# Every file under flights/ is a complete JSON record; no temporary is left.
check_no_partial_record() {
  python3 - "$1" <<'EOF' || fail "a partial record or temporary file was left in $1"
import json, os, sys
bad = []
for folder, _, names in os.walk(os.path.join(sys.argv[1], "flights")):
    for name in names:
        path = os.path.join(folder, name)
        if ".tmp." in name:
            bad.append(path + " (temporary)")
            continue
        try:
            record = json.load(open(path))
            assert "record_checksum" in record
        except Exception as error:
            bad.append("%s (%s)" % (path, error))
if bad:
    print("\n".join(bad))
    sys.exit(1)
EOF
}

# --- Disk full -------------------------------------------------------------
manifest_bytes=$(stat -c %s "$work/reference/manifest.json")
record_bytes=$(stat -c %s "$work/reference/flights/pid/000000.json")
page=4096
# Room for the manifest (and its temporary) plus about a third of the records.
pages=$(( (manifest_bytes + page - 1) / page * 2 + (2 * flights / 3) * ((record_bytes + page - 1) / page) + 4 ))
size_kib=$(( pages * page / 1024 ))

cat >"$work/disk_full.sh" <<EOF
set -u
mkdir -p "$work/disk"
mount -t tmpfs -o size=${size_kib}k,mode=0755 tmpfs "$work/disk" || exit 99
code=0
"$ridgeline" run "$spec" ${args[*]} --out "$work/disk/out" >"$work/full.out" 2>"$work/full.err" || code=\$?
echo "\$code" >"$work/full.code"
cp -a "$work/disk/out" "$work/full_snapshot" 2>/dev/null
mount -o remount,size=64m "$work/disk"          # free space
code=0
"$ridgeline" run "$spec" ${args[*]} --out "$work/disk/out" --resume >"$work/resumed.out" 2>&1 || code=\$?
echo "\$code" >"$work/resumed.code"
rm -rf "$work/disk_resumed"
cp -a "$work/disk/out" "$work/disk_resumed"
umount "$work/disk"
EOF
mode=tmpfs
if ! unshare -m --propagation private bash "$work/disk_full.sh" 2>"$work/unshare.err"; then mode=ulimit; fi
if [ "$mode" = tmpfs ] && [ "$(id -u)" -ne 0 ] && ! unshare -rm --propagation private bash "$work/disk_full.sh" 2>>"$work/unshare.err"; then
  mode=ulimit
fi
if [ "$mode" = ulimit ] || [ ! -f "$work/full.code" ]; then
  mode=ulimit
  # A record is larger than 1 KiB: the first record write fails with EFBIG.
  code=0
  (ulimit -f 1; "$ridgeline" run "$spec" "${args[@]}" --out "$work/limited" >"$work/full.out" 2>"$work/full.err") || code=$?
  echo "$code" >"$work/full.code"
  cp -a "$work/limited" "$work/full_snapshot"
  code=0
  "$ridgeline" run "$spec" "${args[@]}" --out "$work/limited" --resume >"$work/resumed.out" 2>&1 || code=$?
  echo "$code" >"$work/resumed.code"
  cp -a "$work/limited" "$work/disk_resumed"
fi
echo "disk full by $mode (tmpfs of ${size_kib} KiB, or ulimit -f 1):"
echo "  run exit $(cat "$work/full.code"): $(cat "$work/full.err")"
[ "$(cat "$work/full.code")" -eq 73 ] || fail "expected exit 73 on a full disk"
grep -Eq "No space left on device|File too large" "$work/full.err" || fail "no disk-full reason in the message"
grep -q "$work" "$work/full.err" || fail "the message does not name the file"
check_no_partial_record "$work/full_snapshot"
kept=$(find "$work/full_snapshot/flights" -name '[0-9]*.json' 2>/dev/null | wc -l)
echo "  $kept records kept; resume after freeing space: exit $(cat "$work/resumed.code"), $(head -1 "$work/resumed.out")"
[ "$(cat "$work/resumed.code")" -eq 0 ] || fail "resume after freeing space failed: $(cat "$work/resumed.out")"
diff -r "$work/reference" "$work/disk_resumed" || fail "resumed run differs from the uninterrupted one"
echo "  byte-identical to the uninterrupted run"

# --- Permissions -----------------------------------------------------------
as_user=()
if [ "$(id -u)" -eq 0 ]; then as_user=(setpriv --reuid=65534 --regid=65534 --clear-groups --); fi
mkdir -p "$work/perm"
# (a) the output directory cannot be created: its parent is read-only.
mkdir -p "$work/perm/readonly"
chmod 555 "$work/perm/readonly"
code=0
"${as_user[@]}" "$ridgeline" run "$spec" "${args[@]}" --out "$work/perm/readonly/out" >/dev/null 2>"$work/perm_a.err" || code=$?
echo "read-only parent: run exit $code: $(cat "$work/perm_a.err")"
[ "$code" -eq 73 ] || fail "expected exit 73 for an uncreatable output directory"
grep -q "Permission denied" "$work/perm_a.err" || fail "no permission reason in the message"
[ ! -e "$work/perm/readonly/out" ] || fail "something was written"
# (b) a campaign half done, its flights folder made read-only, then resumed.
cp -a "$work/full_snapshot" "$work/perm/half"
[ "$(id -u)" -eq 0 ] && chown -R 65534:65534 "$work/perm/half"
before=$(cd "$work/perm/half" && find . -type f | sort | xargs sha256sum)
chmod -R a-w "$work/perm/half/flights"
code=0
"${as_user[@]}" "$ridgeline" run "$spec" "${args[@]}" --out "$work/perm/half" --resume >/dev/null 2>"$work/perm_b.err" || code=$?
echo "read-only flights folder: resume exit $code: $(cat "$work/perm_b.err")"
[ "$code" -eq 73 ] || fail "expected exit 73 for a read-only flights folder"
grep -q "Permission denied" "$work/perm_b.err" || fail "no permission reason in the message"
after=$(cd "$work/perm/half" && find . -type f | sort | xargs sha256sum)
[ "$before" = "$after" ] || fail "the refused resume changed the directory"
chmod -R u+w "$work/perm/half/flights"
code=0
"${as_user[@]}" "$ridgeline" run "$spec" "${args[@]}" --out "$work/perm/half" --resume >"$work/perm_c.out" 2>&1 || code=$?
[ "$code" -eq 0 ] || fail "resume after restoring the permission failed: $(cat "$work/perm_c.out")"
diff -r "$work/reference" "$work/perm/half" || fail "resumed run differs from the uninterrupted one"
echo "  after chmod u+w: resume exit 0, byte-identical to the uninterrupted run"
# (c) gate's default outputs in a read-only campaign directory.
cp -a "$work/reference" "$work/perm/gated"
[ "$(id -u)" -eq 0 ] && chown -R 65534:65534 "$work/perm/gated"
chmod a-w "$work/perm/gated"
code=0
"${as_user[@]}" "$ridgeline" gate "$work/perm/gated" --gates "$source_dir/tests/campaigns/data/small_gates.json" >/dev/null 2>"$work/perm_d.err" || code=$?
echo "read-only campaign directory: gate exit $code: $(cat "$work/perm_d.err")"
[ "$code" -eq 73 ] || fail "expected exit 73 when gate cannot write gates.junit.xml"
chmod u+w "$work/perm/gated"
echo "PASS: disk full ($mode) and permission errors: exit 73 with the file and reason, nothing half-written, resumable"
