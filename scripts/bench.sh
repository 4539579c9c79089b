#!/usr/bin/env bash
# Whole-pipeline and micro-benchmarks.
#   scripts/bench.sh [--runs N] [--quick] [--no-micro]
#     --runs N     runs of each (data, mode) pair (default 5)
#     --quick      1 run, the 51-frame KITTI clip only (no synthetic sequence)
#     --no-micro   skip the Google Benchmark micro-benchmarks
# Builds Release (scripts/build.sh), renders a 500-frame synthetic sequence once into
# bench_output/synth (reused when it is complete), runs `stereovo run` in pnp, ba and ba --refine
# modes on the shared clips ../shared/data/kitti/sequences/06 and euroc/V1_01_micro (raw cameras,
# rectified on load) and on the synthetic sequence, each
# run under /usr/bin/time -v (peak RSS) with --report (per-stage times), and prints a table. Runs
# build/bin/stereovo_bench. Raw outputs stay in bench_output/. Timings are wall times: on a
# shared machine they depend on what else runs.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

runs=5
quick=0
micro=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --runs)
      [[ $# -ge 2 && "$2" =~ ^[1-9][0-9]*$ ]] || { echo "bench: --runs needs a positive integer" >&2; exit 2; }
      runs=$2; shift 2 ;;
    --quick) quick=1; shift ;;
    --no-micro) micro=0; shift ;;
    -h|--help) sed -n '2,12p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if [[ $quick -eq 1 ]]; then runs=1; fi

synth_frames=500
build_dir=${BUILD_DIR:-$root/build}
out=$root/bench_output
clip=$root/../shared/data/kitti/sequences/06
euroc=$root/../shared/data/euroc/V1_01_micro

"$root/scripts/setup.sh" --bench
BUILD_TYPE=Release JOBS=${JOBS:-2} "$root/scripts/build.sh"
bin=$build_dir/bin/stereovo
mkdir -p "$out/runs"

# Data sets: name and sequence folder.
data_names=()
data_dirs=()
if [[ -f "$clip/calib.txt" ]]; then
  data_names+=(kitti06); data_dirs+=("$(cd "$clip" && pwd)")
else
  echo "bench: shared clip not found ($clip), skipped" >&2
fi
# The EuRoC clip: raw 752x480 cameras, rectified on load (its "rectify" column is the remap).
if [[ -f "$euroc/mav0/cam0/data.csv" ]]; then
  data_names+=(euroc_v101); data_dirs+=("$(cd "$euroc" && pwd)")
else
  echo "bench: shared EuRoC clip not found ($euroc), skipped" >&2
fi
if [[ $quick -eq 0 ]]; then
  synth_dir=$out/synth/sequences/00
  count() { find "$1" -maxdepth 1 -name '*.png' 2>/dev/null | wc -l; }
  if [[ -f "$synth_dir/calib.txt" && -f "$synth_dir/times.txt" && -f "$out/synth/poses/00.txt" &&
        $(count "$synth_dir/image_0") -eq $synth_frames && $(count "$synth_dir/image_1") -eq $synth_frames ]]; then
    echo "bench: reusing $synth_dir ($synth_frames frames)" >&2
  else
    echo "bench: rendering $synth_frames synthetic frames into $out/synth" >&2
    rm -rf "$out/synth"
    "$bin" synth --output "$out/synth" --frames $synth_frames --seed 1 --name 00
  fi
  data_names+=(synth500); data_dirs+=("$synth_dir")
fi
if [[ ${#data_names[@]} -eq 0 ]]; then
  echo "bench: no data to run on" >&2
  exit 1
fi

# Runs. Each leaves NAME_MODE_I.json (report), .time (/usr/bin/time -v) and .txt (trajectory).
rm -f "$out"/runs/*
# ba_refine: ba with the batch refinement (its peak RSS is the refinement's memory).
for d in "${!data_names[@]}"; do
  for mode in pnp ba ba_refine; do
    args=(--mode "${mode%_refine}")
    [[ $mode == ba_refine ]] && args+=(--refine)
    for ((i = 1; i <= runs; i++)); do
      tag=${data_names[$d]}_${mode}_$i
      echo "bench: $tag" >&2
      /usr/bin/time -v -o "$out/runs/$tag.time" \
        "$bin" run --sequence "${data_dirs[$d]}" "${args[@]}" --quiet \
        --output "$out/runs/$tag.txt" --report "$out/runs/$tag.json"
    done
  done
done

python3 - "$out/runs" "$runs" "${data_names[@]}" <<'EOF' | tee "$out/summary.txt"
import json, os, re, statistics, sys

runs_dir, runs = sys.argv[1], int(sys.argv[2])
names = sys.argv[3:]
stages = ["decode", "rectify", "detect", "stereo", "associate", "pose", "backend", "frame"]

def elapsed_seconds(text):
    m = re.search(r"Elapsed \(wall clock\) time.*: (?:(\d+):)?(\d+):(\d+(?:\.\d+)?)", text)
    h, mnt, s = m.groups()
    return int(h or 0) * 3600 + int(mnt) * 60 + float(s)

def rss_mb(text):
    return int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", text).group(1)) / 1024.0

def fmt(values):
    return "-" if not values else "%.1f" % statistics.median(values)

header = ["data", "mode", "runs", "frames", "fps", "fps min", "fps max", "report fps"]
header += [s + " ms" for s in stages] + ["peak RSS MB"]
rows = []
for name in names:
    for mode in ["pnp", "ba", "ba_refine"]:
        fps, report_fps, rss, frames = [], [], [], None
        med = {s: [] for s in stages}
        p95 = {s: [] for s in stages}
        for i in range(1, runs + 1):
            base = os.path.join(runs_dir, "%s_%s_%d" % (name, mode, i))
            with open(base + ".json") as f:
                report = json.load(f)
            with open(base + ".time") as f:
                t = f.read()
            frames = report["frames"]
            fps.append(frames / elapsed_seconds(t))
            report_fps.append(report["fps"])
            rss.append(rss_mb(t))
            for s in stages:
                st = report.get("stages", {}).get(s)
                if st:
                    med[s].append(st["median_ms"])
                    p95[s].append(st["p95_ms"])
        row = [name, mode, str(runs), str(frames), fmt(fps), "%.1f" % min(fps), "%.1f" % max(fps),
               fmt(report_fps)]
        row += ["%s/%s" % (fmt(med[s]), fmt(p95[s])) if med[s] else "-" for s in stages]
        row.append("%.0f" % max(rss))
        rows.append(row)

print("fps: frames / wall seconds of the whole process (/usr/bin/time, decode and start-up "
      "included), median, min and max over the runs; report fps: the run's own frames / loop "
      "seconds. Stage columns: median over the runs of the per-run median / p95 ms per frame. "
      "Peak RSS: max over the runs.")
widths = [max(len(r[c]) for r in [header] + rows) for c in range(len(header))]
line = lambda r: "| " + " | ".join(v.ljust(w) for v, w in zip(r, widths)) + " |"
print(line(header))
print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
for r in rows:
    print(line(r))
EOF

if [[ $micro -eq 1 ]]; then
  echo
  echo "micro-benchmarks (build/bin/stereovo_bench, 3 repetitions, aggregates):"
  "$build_dir/bin/stereovo_bench" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/micro.json" --benchmark_out_format=json | tee "$out/micro.txt"
fi
