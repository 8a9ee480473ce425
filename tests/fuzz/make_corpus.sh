#!/bin/sh
# Builds the seed corpora of the fuzz targets (tests/fuzz/) from this repository's own outputs:
# the presets' resolved scenario.yaml, every key's --set from them, --vary specs over those keys
# (the README's forms), references cut from the runs' own ref_x_m/ref_y_m/t_s, the head of a
# samples.csv and of measurements.csv, and a small batch's manifest and failure.json.
#   tests/fuzz/make_corpus.sh FIELDTRACK OUT_DIR     (FIELDTRACK: a Release build's executable)
# Writes OUT_DIR/<target>/ for every target; about 10 s.
set -eu
ft=$(realpath "$1")
out=$2
py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for t in scenario_yaml set_spec vary_spec reference_csv batch_manifest failure_json samples_csv measurement_log; do
  mkdir -p "$out/$t"
done

for preset in paper mud kinematic dry hard; do
  "$ft" run --preset "$preset" --seed 1 --log-measurements --out "$work/$preset" >/dev/null
  cp "$work/$preset/scenario.yaml" "$out/scenario_yaml/$preset.yaml"
done
printf 'preset: mud\nnmpc:\n  horizon: 20\n' >"$out/scenario_yaml/nested.yaml"
printf 'preset: kinematic\nseed: 3\n' >"$out/scenario_yaml/small.yaml"

# Every key at its resolved value (summary.json's scenario), and --vary specs over them.
"$py" - "$work/paper/summary.json" "$work/mud/summary.json" "$out" <<'PY'
import json, sys
out = sys.argv[-1]
keys = {}
for path in sys.argv[1:-1]:
    def flatten(prefix, node):
        for k, v in node.items():
            name = prefix + k
            if isinstance(v, dict):
                flatten(name + ".", v)
            else:
                text = json.dumps(v) if not isinstance(v, str) else v
                keys.setdefault(name, set()).add(text.lower() if isinstance(v, bool) else text)
    flatten("", json.load(open(path))["scenario"])
n = 0
for name, values in sorted(keys.items()):
    for v in sorted(values):
        open(f"{out}/set_spec/{n}", "w").write(f"{name}={v}")
        open(f"{out}/vary_spec/{n}", "w").write(f"{name}={','.join(sorted(values | {v}))}")
        n += 1
specs = ["kinematic.kappa=uniform(0.7,1)", "kinematic.mu=normal(0.9,0.05)",
         "controller=choice(nmpc,stanley,pure_pursuit)",
         "estimator+nmpc.fixed_params+controller=mhe+false+nmpc,ekf+false+nmpc,mhe+true+nmpc",
         "seed=1,2"]
for i, s in enumerate(specs):
    open(f"{out}/vary_spec/spec{i}", "w").write(s)
PY

# References: the runs' own reference points, as x,y and as x,y,t, every 10th sample.
"$py" - "$work/paper/samples.csv" "$work/kinematic/samples.csv" "$out/reference_csv" <<'PY'
import csv, sys
out = sys.argv[-1]
for i, path in enumerate(sys.argv[1:-1]):
    rows = list(csv.DictReader(open(path)))[::10]
    with open(f"{out}/xy{i}.csv", "w") as f:
        f.write("x,y\n" + "".join(f"{r['ref_x_m']},{r['ref_y_m']}\n" for r in rows))
    with open(f"{out}/xyt{i}.csv", "w") as f:
        f.write("x,y,t\n" + "".join(f"{r['ref_x_m']},{r['ref_y_m']},{r['t_s']}\n" for r in rows[:40]))
PY

# Heads of a few rows: a reader's cost grows with its input, and the mutations that matter (a
# garbled field, a missing column, a row out of order) need only a few rows to act on.
head -n 6 "$work/paper/samples.csv" >"$out/samples_csv/paper_head.csv"
head -n 6 "$work/kinematic/samples.csv" >"$out/samples_csv/kinematic_head.csv"
# Measurement logs: the head of the Bullet run's (with the IMU's columns) and the kinematic one's.
head -n 6 "$work/paper/measurements.csv" >"$out/measurement_log/paper_head.csv"
head -n 6 "$work/kinematic/measurements.csv" >"$out/measurement_log/kinematic_head.csv"

# A small batch: its manifest, and failure.json of runs whose child is made to fail.
"$ft" batch --preset kinematic --runs 1 --jobs 1 --vary 'controller=nmpc,stanley' \
  --out "$work/batch" >/dev/null 2>&1 || true
cp "$work/batch/batch_manifest.json" "$out/batch_manifest/kinematic.json"
FIELDTRACK_BATCH_WRAPPER=false "$ft" batch --preset kinematic --runs 1 --jobs 1 \
  --out "$work/failing" >/dev/null 2>&1 || true
cp "$work/failing/batch_manifest.json" "$out/batch_manifest/failing.json"
cp "$work/failing/runs/0/failure.json" "$out/failure_json/wrapper_false.json"
printf '{"index": 0, "status": "failed", "reason": "signal 11 (SIGSEGV)"}\n' \
  >"$out/failure_json/signal.json"
