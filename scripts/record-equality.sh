#!/usr/bin/env bash
# Before/after check for changes that must not move a flight result: every
# shipped campaign (campaigns/specs/*.json) is run by two ridgeline binaries and
# the campaign directories must be equal byte for byte (the records and
# summary.json; manifest.json but for the build's git_revision and the
# manifest checksum over it); `fly --json` of flight 1 of every variant must print the same and its
# `--trace` CSV must be equal; and the
# second binary must replay every record the first one wrote.
#   scripts/record-equality.sh OLD_BINARY NEW_BINARY [FLIGHTS]   # FLIGHTS per variant, default 6
# ACROSS_FORMATS=1 leaves the manifests' record format out of the comparison,
# for a new format that moves some campaigns and must leave the others equal.
# Exits 0 when everything is equal, 1 on the first difference (named).
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: scripts/record-equality.sh OLD_BINARY NEW_BINARY [FLIGHTS]" >&2
  exit 64
fi
old=$(realpath "$1")
new=$(realpath "$2")
flights=${3:-6}
cd "$(dirname "$0")/.."
work=$(mktemp -d /tmp/ridgeline-record-equality.XXXXXX)
trap 'rm -rf "$work"' EXIT
status=0
for spec in campaigns/specs/*.json; do
  name=$(basename "$spec" .json)
  "$old" run "$spec" --out "$work/old/$name" --flights "$flights" --threads 2 > /dev/null
  "$new" run "$spec" --out "$work/new/$name" --flights "$flights" --threads 2 > /dev/null
  for side in old new; do
    python3 - "$work/$side/$name/manifest.json" "$work/$side/$name.manifest" "${ACROSS_FORMATS:-0}" <<'PY'
import json, sys
manifest = json.load(open(sys.argv[1]))
for key in ("git_revision", "manifest_checksum") + (("format",) if sys.argv[3] == "1" else ()):
    manifest.pop(key, None)
json.dump(manifest, open(sys.argv[2], "w"), indent=2, sort_keys=True)
PY
  done
  if ! { diff -r --exclude=manifest.json "$work/old/$name" "$work/new/$name" &&
         diff "$work/old/$name.manifest" "$work/new/$name.manifest"; } > "$work/$name.diff"; then
    echo "record-equality: $name: campaign directories differ:"; head -20 "$work/$name.diff"; status=1; continue
  fi
  records=0
  for variant_dir in "$work/old/$name/flights"/*/; do
    variant=$(basename "$variant_dir")
    if ! cmp -s <("$old" fly "$spec" --variant "$variant" --flight 1 --json) \
                <("$new" fly "$spec" --variant "$variant" --flight 1 --json); then
      echo "record-equality: $name/$variant: fly --json differs"; status=1
    fi
    "$old" fly "$spec" --variant "$variant" --flight 1 --trace "$work/old.csv" --force > /dev/null
    "$new" fly "$spec" --variant "$variant" --flight 1 --trace "$work/new.csv" --force > /dev/null
    if ! cmp -s "$work/old.csv" "$work/new.csv"; then
      echo "record-equality: $name/$variant: fly --trace differs"; status=1
    fi
    for record in "$variant_dir"*.json; do
      flight=$((10#$(basename "$record" .json)))
      if ! "$new" replay "$work/old/$name" --variant "$variant" --flight "$flight" > /dev/null; then
        echo "record-equality: $name/$variant/$flight: replay by the new binary differs"; status=1
      fi
      records=$((records + 1))
    done
  done
  echo "record-equality: $name: $records records equal, fly --json and --trace equal, replayed"
done
exit $status
