#!/usr/bin/env python3
"""Kill a running campaign with SIGKILL at 20 random moments, resume it with
--resume each time, and check that the final directory equals an
uninterrupted run's byte for byte with no flight lost or duplicated
(docs/reliability.md, "Faults").

Usage: kill_resume_test.py RIDGELINE SOURCE_DIR WORK_DIR [KILLS] [SEED]

The kill moments come from Python's Mersenne Twister seeded with SEED
(default 9) and are printed, so a failure is reproduced by running the script
again. A moment is taken from an event of the attempt, not from its start
alone, because the machine's load changes during a run: "s<t>" kills t
seconds after the start (t uniform over the start-up time: spec, manifest,
resume checks); "f<t>" kills t seconds after the attempt's first new record
(t uniform over two flight times: mid-flight, mid-write). The driver polls
the flight folders itself, every millisecond and without starting a process,
so on a fast machine the first new record is seen within a flight or two.

Only kills that hit a running process count. If a round's campaign completes
before all kills have landed (a fast machine, a long pause of this driver),
that round is resumed to the end and checked, and a new round starts in a
fresh directory; the test fails if fewer than KILLS kills land in
MAX_ROUNDS rounds.
"""
import filecmp
import json
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time

FLIGHTS = 60  # per variant
THREADS = 2
MAX_ROUNDS = 4
RECORD_NAME = re.compile(r"^[0-9]+\.json$")


def main():
    ridgeline, source_dir, work = sys.argv[1], sys.argv[2], sys.argv[3]
    kills = int(sys.argv[4]) if len(sys.argv) > 4 else 20
    seed = int(sys.argv[5]) if len(sys.argv) > 5 else 9
    spec = os.path.join(source_dir, "tests", "campaigns", "data", "small_campaign.json")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)

    def command(out, *extra):
        return [ridgeline, "run", spec, "--flights", str(FLIGHTS), "--threads", str(THREADS),
                "--no-progress", "--out", out, *extra]

    # The uninterrupted reference, timed to scale the kill moments.
    start = time.monotonic()
    with open(os.path.join(work, "reference.log"), "w") as log:
        subprocess.run(command(os.path.join(work, "reference")), stdout=log, check=True)
    reference_ms = (time.monotonic() - start) * 1000.0
    variants = json.load(open(os.path.join(work, "reference", "manifest.json")))["variants"]
    total = FLIGHTS * len(variants)
    # Start-up: the wall time of a one-flight run (spec, CSV, manifest, first flight).
    start = time.monotonic()
    subprocess.run([ridgeline, "run", spec, "--flights", "1", "--variants", "pid", "--threads", "1",
                    "--no-progress", "--out", os.path.join(work, "startup")],
                   stdout=subprocess.DEVNULL, check=True)
    startup_ms = (time.monotonic() - start) * 1000.0
    print("reference run: %d ms for %d flights; start-up + 1 flight: %d ms" % (reference_ms, total, startup_ms))

    flight_ms = reference_ms * THREADS / total
    generator = random.Random(seed)

    def next_moment():
        if generator.random() < 0.5:
            return "s%.3f" % (generator.uniform(0, startup_ms) / 1000.0)
        return "f%.3f" % (generator.uniform(0, 2.0 * flight_ms) / 1000.0)

    moments = [next_moment() for _ in range(kills)]
    print("kill moments (seed %d; s = after start, f = after the first new record; seconds): %s"
          % (seed, " ".join(moments)))

    landed = finished_early = progressed = 0
    failures = []
    attempt = 0
    for round_index in range(MAX_ROUNDS):
        killed = os.path.join(work, "killed" if round_index == 0 else "killed_%d" % (round_index + 1))
        records_before = 0
        first_attempt_of_round = True
        while landed < kills:
            if attempt >= len(moments):
                moments.append(next_moment())
                print("extra kill moment: %s" % moments[-1])
            moment = moments[attempt]
            extra = () if first_attempt_of_round else ("--resume",)
            with open(os.path.join(work, "attempt_%d.log" % attempt), "w") as log:
                process = subprocess.Popen(command(killed, *extra), stdout=log, stderr=subprocess.STDOUT)
            if moment[0] == "f":
                # Wait (at most 60 s) for the attempt's first new record, then the delay.
                deadline = time.monotonic() + 60.0
                while time.monotonic() < deadline and process.poll() is None:
                    if count_records(killed) > records_before:
                        break
                    time.sleep(0.001)
            time.sleep(float(moment[1:]))
            try:
                process.send_signal(signal.SIGKILL)
            except ProcessLookupError:
                pass
            code = process.wait()
            attempt += 1
            first_attempt_of_round = False
            if code == -signal.SIGKILL:
                landed += 1
            elif code == 0:
                finished_early += 1
            else:
                print("FAIL: attempt %d exited with %d" % (attempt - 1, code))
                print(open(os.path.join(work, "attempt_%d.log" % (attempt - 1))).read())
                return 1
            records = count_records(killed)
            if records < records_before:
                print("FAIL: records went from %d to %d after kill %d" % (records_before, records, attempt))
                return 1
            if records > records_before:
                progressed += 1
            records_before = records
            print("kill %d at %s: %d records on disk%s" % (attempt, moment, records,
                                                           "" if code != 0 else " (finished before its moment)"))
            if code == 0 and records == total:
                break  # this round's campaign is complete: check it, then start another
        failures += check_round(command, killed, work, FLIGHTS)
        if landed >= kills or round_index + 1 == MAX_ROUNDS:
            break
        print("round %d complete with %d of %d kills landed: a new round in a fresh directory"
              % (round_index + 1, landed, kills))

    print("kills: %d landed while running (%d after new records were written, the others in start-up or "
          "mid-flight), %d attempts finished before their kill moment" % (landed, progressed, finished_early))
    if landed < kills:
        failures.append("only %d of %d kills hit a running campaign in %d rounds" % (landed, kills, MAX_ROUNDS))
    if failures:
        for failure in failures:
            print("FAIL: " + failure)
        return 1
    print("PASS: %d SIGKILLs survived, 0 flights lost, 0 duplicated, byte-identical to the uninterrupted run"
          % landed)
    return 0


def count_records(root):
    """Records (flights/<variant>/NNNNNN.json) on disk under root."""
    count = 0
    try:
        folders = list(os.scandir(os.path.join(root, "flights")))
    except FileNotFoundError:
        return 0
    for folder in folders:
        try:
            count += sum(1 for entry in os.scandir(folder.path) if RECORD_NAME.match(entry.name))
        except FileNotFoundError:
            pass
    return count


def check_round(command, killed, work, flights):
    """Resumes `killed` to the end; returns the ways it differs from the reference."""
    if subprocess.run(["pgrep", "-f", "--", "--out " + killed + "( |$)"], stdout=subprocess.DEVNULL).returncode == 0:
        return ["a killed run of %s is still alive" % killed]
    with open(os.path.join(work, os.path.basename(killed) + "_final.log"), "w+") as log:
        subprocess.run(command(killed, "--resume"), stdout=log, check=True)
        log.seek(0)
        print("final resume of %s: %s" % (os.path.basename(killed), log.readline().strip()))
    problems = compare_trees(os.path.join(work, "reference"), killed)
    if problems:
        return ["%s differs from the uninterrupted run: %s" % (killed, "; ".join(problems[:20]))]
    # No flight lost or duplicated: every (variant, index) exactly once, each
    # record holding its own index, and nothing else in the flight folders.
    manifest = json.load(open(os.path.join(killed, "manifest.json")))
    count = 0
    for variant in manifest["variants"]:
        folder = os.path.join(killed, "flights", variant)
        names = sorted(os.listdir(folder))
        expected = ["%06d.json" % k for k in range(flights)]
        if names != expected:
            problems.append("%s: files %s, expected %06d.json..%06d.json" % (variant, names[:3] + ["..."], 0,
                                                                           flights - 1))
        for name in names:
            record = json.load(open(os.path.join(folder, name)))
            count += 1
            if record["flight"] != int(name[:6]) or record["variant"] != variant:
                problems.append("%s/%s holds flight %s of %s" % (variant, name, record["flight"], record["variant"]))
    print("records: %d (expected %d), flight indices checked" % (count, flights * len(manifest["variants"])))
    if count != flights * len(manifest["variants"]):
        problems.append("%d records, expected %d" % (count, flights * len(manifest["variants"])))
    return problems


def compare_trees(left, right):
    """Byte-for-byte comparison of two directory trees (as diff -r)."""
    problems = []
    comparison = filecmp.dircmp(left, right)
    pending = [(comparison, "")]
    while pending:
        node, prefix = pending.pop()
        problems += ["only in reference: " + prefix + name for name in node.left_only]
        problems += ["only in resumed: " + prefix + name for name in node.right_only]
        for name in node.common_files:
            if not filecmp.cmp(os.path.join(node.left, name), os.path.join(node.right, name), shallow=False):
                problems.append("differs: " + prefix + name)
        problems += ["type differs: " + prefix + name for name in node.common_funny]
        pending += [(child, prefix + name + "/") for name, child in node.subdirs.items()]
    return problems


if __name__ == "__main__":
    sys.exit(main())
