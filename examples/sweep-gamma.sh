#!/usr/bin/env bash
# A sweep of the vibration intensity Gamma = A (2 pi f)^2 / g at a fixed frequency: one vibrated-packing job per
# Gamma, each run by `cubepack run` into its own folder, then one table of the results.
#
#   examples/sweep-gamma.sh                   # Gamma = 1 1.5 2 3 4 5 at f = 50 Hz, 500 cubes, 100 cycles
#   N=150 CYCLES=10 examples/sweep-gamma.sh   # a quick look
#
# Environment (defaults in brackets):
#   GAMMAS    the intensities ["1 1.5 2 3 4 5"]
#   FREQUENCY f in Hz [50]
#   N         cubes per job [from the template: 500]
#   CYCLES    vibration cycles [from the template: 100]
#   THREADS   threads per job [from the template: 1; 0 for all cores]
#   TEMPLATE  the job every run starts from [examples/sweep-gamma.json]
#   OUT       the sweep's folder [runs/sweep-gamma]; Gamma g goes to OUT/gamma-g/
#   CUBEPACK  the executable [build/cli/cubepack]
#
# A job already finished (its summary.json exists) is not run again; one that was stopped (a checkpoint.h5
# but no summary.json) is resumed. Writes OUT/sweep-gamma.txt (a table for people) and OUT/sweep-gamma.csv
# (for plotting): Gamma, amplitude A, loose density, final density and its standard error, mean CN and P4.
# Densities are the true-cube solid fraction of the sampling region (the headline density).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
GAMMAS="${GAMMAS:-1 1.5 2 3 4 5}"
FREQUENCY="${FREQUENCY:-50}"
TEMPLATE="${TEMPLATE:-$here/sweep-gamma.json}"
OUT="${OUT:-runs/sweep-gamma}"
CUBEPACK="${CUBEPACK:-$root/build/cli/cubepack}"
PYTHON=/usr/bin/python3

if [[ ! -x "$CUBEPACK" ]]; then
  echo "sweep-gamma: no executable at $CUBEPACK (run 'make build', or set CUBEPACK)" >&2
  exit 2
fi
mkdir -p "$OUT"

folders=()
for gamma in $GAMMAS; do
  folder="$OUT/gamma-$gamma"
  folders+=("$folder")
  if [[ -f "$folder/summary.json" ]]; then
    echo "== Gamma = $gamma: done already ($folder/summary.json)" >&2
    continue
  fi
  if [[ -f "$folder/checkpoint.h5" && -f "$folder/job.json" ]]; then
    echo "== Gamma = $gamma: resuming $folder" >&2
    "$CUBEPACK" run --resume "$folder"
    continue
  fi
  job="$OUT/job-gamma-$gamma.json"
  GAMMA="$gamma" FREQUENCY="$FREQUENCY" N="${N:-}" CYCLES="${CYCLES:-}" THREADS="${THREADS:-}" \
    "$PYTHON" - "$TEMPLATE" "$job" <<'PY'
import json, os, sys
template, out = sys.argv[1], sys.argv[2]
with open(template) as f:
    job = json.load(f)
gamma = float(os.environ["GAMMA"])
job["name"] = "sweep-gamma-" + os.environ["GAMMA"]
vibration = job.setdefault("vibration", {})
for key in ("amplitude", "frequency", "gamma"):
    vibration.pop(key, None)
vibration["gamma"] = gamma
vibration["frequency"] = float(os.environ["FREQUENCY"])
if os.environ.get("N"):
    job.setdefault("particle", {})["count"] = int(os.environ["N"])
if os.environ.get("CYCLES"):
    vibration.pop("duration", None)
    vibration["cycles"] = float(os.environ["CYCLES"])
if os.environ.get("THREADS"):
    job["threads"] = int(os.environ["THREADS"])
with open(out, "w") as f:
    json.dump(job, f, indent=2)
    f.write("\n")
PY
  echo "== Gamma = $gamma: $folder" >&2
  "$CUBEPACK" run "$job" --out "$folder"
done

"$PYTHON" - "$OUT" "${folders[@]}" <<'PY'
import json, math, os, sys
out, folders = sys.argv[1], sys.argv[2:]

def number(x):
    return float(x) if isinstance(x, (int, float)) else float("nan")

rows = []
for folder in folders:
    with open(os.path.join(folder, "job.json")) as f:
        job = json.load(f)
    with open(os.path.join(folder, "summary.json")) as f:
        s = json.load(f)
    v = job["vibration"]
    g = math.sqrt(sum(c * c for c in job["gravity"]))
    f_hz = v["frequency"]
    gamma = v["gamma"] if "gamma" in v else v["amplitude"] * (2 * math.pi * f_hz) ** 2 / g
    amplitude = v["amplitude"] if "amplitude" in v else gamma * g / (2 * math.pi * f_hz) ** 2
    rows.append({
        "gamma": gamma,
        "frequency_hz": f_hz,
        "amplitude_m": amplitude,
        "count": job["particle"]["count"],
        "cycles": v.get("cycles", number(v.get("duration")) * f_hz),
        "loose_density": number(s["loose_density"]["solid"]),
        "final_density": number(s["final_density"]["solid"]),
        "final_density_error": number(s["final_density"]["solid_error"]),
        "final_envelope_density": number(s["final_density"]["envelope"]),
        "mean_cn": number(s["coordination"]["mean_in_region"]),
        "p4": number(s["order"]["p4"]),
        "folder": folder,
    })
rows.sort(key=lambda r: r["gamma"])

columns = list(rows[0].keys()) if rows else []
with open(os.path.join(out, "sweep-gamma.csv"), "w") as f:
    f.write(",".join(columns) + "\n")
    for r in rows:
        f.write(",".join(repr(r[c]) if isinstance(r[c], float) else str(r[c]) for c in columns) + "\n")

with open(os.path.join(out, "sweep-gamma.txt"), "w") as f:
    f.write("Vibrated packing of cubes: density against the vibration intensity Gamma = A (2 pi f)^2 / g\n")
    f.write("(density: true-cube solid fraction of the sampling region; loose: after pouring, final: after relaxing)\n\n")
    f.write(f"{'Gamma':>6} {'f (Hz)':>7} {'A (mm)':>8} {'N':>6} {'cycles':>7} {'loose':>7} "
            f"{'final':>7} {'+-':>7} {'CN':>6} {'P4':>6}\n")
    for r in rows:
        f.write(f"{r['gamma']:>6.2f} {r['frequency_hz']:>7.1f} {1000 * r['amplitude_m']:>8.4f} {r['count']:>6d} "
                f"{r['cycles']:>7.0f} {r['loose_density']:>7.4f} {r['final_density']:>7.4f} "
                f"{r['final_density_error']:>7.4f} {r['mean_cn']:>6.2f} {r['p4']:>6.3f}\n")
with open(os.path.join(out, "sweep-gamma.txt")) as f:
    sys.stdout.write(f.read())
print(f"\nwrote {os.path.join(out, 'sweep-gamma.txt')} and {os.path.join(out, 'sweep-gamma.csv')}", file=sys.stderr)
PY
