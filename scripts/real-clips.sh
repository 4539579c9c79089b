#!/usr/bin/env bash
# The real clips with one command, beside the figures last recorded.
#   scripts/real-clips.sh [--correction PX] [--config FILE] [--modes "pnp ba"] [--extra "ARGS"]
#                         [--jobs N] [--calibrated] [--record]
#     --correction PX  what 01c adds to 01's P1[0][2] (the right camera's cx; default 1.3)
#     --config FILE    YAML configuration passed to every run and calib-check
#     --modes "M ..."  run modes (default "pnp ba")
#     --extra "ARGS"   more arguments for every run and calib-check (split on spaces)
#     --jobs N         runs at a time (default 1: sequential, the machine has 2 cores)
#     --calibrated     also run every mode on 06, 01 and 01c with the configuration that the
#                      clip's own calib-check wrote (--write-config): rows "pnp+cc", "ba+cc",
#                      the workflow "calibrate, then run"
#     --record         print the tables without the recorded figures, as markdown to paste into
#                      docs/measurements.md ("## Real clips (scripts/real-clips.sh)")
# Clips (../shared/data, read in place; $SHARED overrides ../shared): 06 and 01 (kitti/sequences)
# as recorded, and 01c: 01 with calib.txt's P1[0][2] raised by --correction (P1[0][3] left alone),
# a copy in the work dir whose image_0/ and image_1/ are symlinks to the shared folders. On each,
# in every mode: `stereovo run` (--report), then `stereovo eval` against kitti/poses/NN.txt with
# --align se3 and again with --align sim3: ATE, sim3 ATE and scale, endpoint error and drift, the
# ground-truth path and the estimate's path-length error (from the trajectory), and in ba the
# disparity-offset estimate and its sigma (the run report's backend.disparity_offset_*).
# `stereovo calib-check` on 06, 01, 01c and the raw drive kitti-raw/2011_09_26/
# 2011_09_26_drive_0001_sync: offset, sigma, the offsets of the image's upper and lower halves and
# the sigma with their systematic, the disparity field, the two checks and the verdict (and its
# --write-config file, runs/NN_calib-check.yaml). The raw drive is tried
# as it is first; while stereovo does not read that layout ("not a sequence folder") the script
# converts it: a KITTI-odometry copy in the work dir (image_0/, image_1/ symlinks NNNNNN.png,
# calib.txt with P0 = P_rect_00 and P1 = P_rect_01 of the day's calib_cam_to_cam.txt, times.txt in
# seconds from image_00's first timestamp), and its row says "converted" (input column).
# Each figure is printed beside the one in the last "## Real clips" section of
# docs/measurements.md, as "new (rec old)"; "(rec -)" where none is recorded. Progress on stderr,
# tables on stdout. Exit 0; 1 when a run failed (its row says FAIL; logs in the work dir);
# 2 on bad options, missing data or binary.
# Environment: STEREOVO (binary; default build/bin/stereovo, built with scripts/build.sh when
# missing), OUT (work dir, default real_clips_output/; its runs/ and clips/ are remade on each
# call), SHARED (default ../shared).
# Time: 10-15 s wall sequential (about 18 s CPU) on the 2-core machine with the binary of 7245ab3,
# 10 runs of 51 or 108 frames; --jobs 2: about 9 s.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
me=real-clips

correction=1.3
config=
modes="pnp ba"
extra=
jobs=1
record=0
calibrated=0
die() { echo "$me: $*" >&2; exit 2; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --correction)
      [[ $# -ge 2 && "$2" =~ ^[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)$ ]] || die "--correction needs a number of pixels"
      correction=$2; shift 2 ;;
    --config)
      [[ $# -ge 2 ]] || die "--config needs a file"
      [[ -f "$2" ]] || die "--config: no file '$2'"
      config=$(cd "$(dirname "$2")" && pwd)/$(basename "$2"); shift 2 ;;
    --modes)
      [[ $# -ge 2 ]] || die "--modes needs a list, e.g. \"pnp ba\""
      modes=$2; shift 2 ;;
    --extra)
      [[ $# -ge 2 ]] || die "--extra needs arguments in one word, e.g. --extra \"--seed 2\""
      extra=$2; shift 2 ;;
    --jobs)
      [[ $# -ge 2 && "$2" =~ ^[1-9][0-9]*$ ]] || die "--jobs needs a positive integer"
      jobs=$2; shift 2 ;;
    --record) record=1; shift ;;
    --calibrated) calibrated=1; shift ;;
    -h|--help) sed -n '2,38p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
read -ra mode_list <<<"$modes"
[[ ${#mode_list[@]} -gt 0 ]] || die "--modes is empty"
for m in "${mode_list[@]}"; do
  [[ $m == pnp || $m == ba ]] || die "--modes: unknown mode '$m' (pnp, ba)"
done
read -ra extra_args <<<"$extra"
common_args=()
[[ -n $config ]] && common_args+=(--config "$config")
common_args+=("${extra_args[@]}")

# Data.
shared=${SHARED:-$root/../shared}
data=$shared/data
kitti=$data/kitti
raw_day=$data/kitti-raw/2011_09_26
raw_drive=$raw_day/2011_09_26_drive_0001_sync
[[ -d "$data" ]] || die "no data folder $data (the shared data, read in place; set SHARED to the folder holding data/)"
missing=()
for p in "$kitti/sequences/06/calib.txt" "$kitti/sequences/06/image_0" "$kitti/sequences/06/image_1" \
         "$kitti/sequences/01/calib.txt" "$kitti/sequences/01/image_0" "$kitti/sequences/01/image_1" \
         "$kitti/poses/06.txt" "$kitti/poses/01.txt" "$raw_day/calib_cam_to_cam.txt" \
         "$raw_drive/image_00/data" "$raw_drive/image_01/data" "$raw_drive/image_00/timestamps.txt"; do
  [[ -e "$p" ]] || missing+=("$p")
done
if [[ ${#missing[@]} -gt 0 ]]; then
  echo "$me: shared data missing (expected under $data; set SHARED to the folder holding data/):" >&2
  printf '  %s\n' "${missing[@]}" >&2
  exit 2
fi
data=$(cd "$data" && pwd)
kitti=$data/kitti
raw_day=$data/kitti-raw/2011_09_26
raw_drive=$raw_day/2011_09_26_drive_0001_sync

# Binary.
if [[ -n "${STEREOVO:-}" ]]; then
  bin=$STEREOVO
  [[ -x "$bin" ]] || die "STEREOVO=$bin is not an executable"
else
  bin=${BUILD_DIR:-$root/build}/bin/stereovo
  if [[ ! -x "$bin" ]]; then
    echo "$me: $bin missing, building it (scripts/build.sh)" >&2
    "$root/scripts/build.sh" >&2
  fi
fi
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")

# Work dir: runs/ (trajectories, reports, eval JSON, logs) and clips/ (01c, raw conversion).
out=${OUT:-$root/real_clips_output}
mkdir -p "$out"
out=$(cd "$out" && pwd)
rm -rf "$out/runs" "$out/clips"
mkdir -p "$out/runs" "$out/clips"

# Helpers in python3 (standard library only): calib shift, raw conversion, tables.
py_helpers=
read -r -d '' py_helpers <<'EOF' || true
import calendar, json, math, os, re, sys, time

def die(msg):
    sys.stderr.write("real-clips: %s\n" % msg)
    sys.exit(2)

def shift_calib(src, dst, px):
    # P1[0][2] (the third number of the P1 line) += px; every other line and number verbatim.
    lines, done = [], False
    with open(src) as f:
        for line in f:
            if line.startswith("P1:"):
                nums = line.split()[1:]
                if len(nums) != 12:
                    die("%s: P1 has %d numbers, not 12" % (src, len(nums)))
                nums[2] = "%.12e" % (float(nums[2]) + px)
                line = "P1: " + " ".join(nums) + "\n"
                done = True
            lines.append(line)
    if not done:
        die("%s: no P1 line" % src)
    with open(dst, "w") as f:
        f.writelines(lines)

def parse_stamp(s):
    # "2011-09-26 13:02:25.964389445" -> (whole seconds since the epoch, nanoseconds), as UTC.
    m = re.match(r"^\s*(\d{4})-(\d\d)-(\d\d)[ T](\d\d):(\d\d):(\d\d)(?:\.(\d+))?\s*$", s)
    if not m:
        die("bad timestamp %r" % s)
    y, mo, d, h, mi, sec, frac = m.groups()
    whole = calendar.timegm((int(y), int(mo), int(d), int(h), int(mi), int(sec), 0, 0, 0))
    ns = int(((frac or "") + "000000000")[:9])
    return whole, ns

def convert_raw(drive, cam_to_cam, dst):
    calib = {}
    with open(cam_to_cam) as f:
        for line in f:
            key, sep, rest = line.partition(":")
            if sep:
                calib[key.strip()] = rest.split()
    for key in ("P_rect_00", "P_rect_01"):
        if len(calib.get(key, [])) != 12:
            die("%s: %s has no 12 numbers" % (cam_to_cam, key))
    frames = {}
    for cam_in, cam_out in (("image_00", "image_0"), ("image_01", "image_1")):
        src = os.path.join(drive, cam_in, "data")
        names = sorted(n for n in os.listdir(src) if n.endswith(".png"))
        idx = []
        os.makedirs(os.path.join(dst, cam_out))
        for n in names:
            stem = n[:-4]
            if not stem.isdigit():
                die("%s: unexpected image name %s" % (src, n))
            i = int(stem)
            idx.append(i)
            os.symlink(os.path.join(src, n), os.path.join(dst, cam_out, "%06d.png" % i))
        frames[cam_in] = idx
    left = frames["image_00"]
    if left != frames["image_01"]:
        die("%s: image_00 and image_01 hold different frames" % drive)
    if left != list(range(len(left))):
        die("%s: frames are not numbered 0..%d" % (drive, len(left) - 1))
    with open(os.path.join(drive, "image_00", "timestamps.txt")) as f:
        stamps = [parse_stamp(l) for l in f if l.strip()]
    if len(stamps) != len(left):
        die("%s: %d timestamps for %d frames" % (drive, len(stamps), len(left)))
    w0, n0 = stamps[0]
    with open(os.path.join(dst, "times.txt"), "w") as f:
        for w, n in stamps:
            ns = (w - w0) * 1000000000 + (n - n0)
            if ns < 0:
                die("%s: timestamps go back in time" % drive)
            f.write("%d.%09d\n" % (ns // 1000000000, ns % 1000000000))
    with open(os.path.join(dst, "calib.txt"), "w") as f:
        f.write("P0: " + " ".join(calib["P_rect_00"]) + "\n")
        f.write("P1: " + " ".join(calib["P_rect_01"]) + "\n")
    sys.stderr.write("real-clips: converted %s: %d frames, %.3f s\n"
                     % (drive, len(left), ((stamps[-1][0] - w0) * 1e9 + stamps[-1][1] - n0) / 1e9))

def load(path):
    try:
        with open(path) as f:
            d = json.load(f)
    except (OSError, ValueError):
        return None
    if isinstance(d, list):
        d = d[0] if d else None
    return d if isinstance(d, dict) else None

def path_length(traj):
    # Sum of the step lengths of a KITTI-format trajectory (translation: numbers 4, 8, 12).
    total, prev = 0.0, None
    with open(traj) as f:
        for line in f:
            v = line.split()
            if len(v) < 12:
                continue
            t = (float(v[3]), float(v[7]), float(v[11]))
            if prev is not None:
                total += math.sqrt(sum((a - b) ** 2 for a, b in zip(t, prev)))
            prev = t
    return total

def num(v, fmt):
    return "-" if v is None else fmt % v

ODO_COLS = ["clip", "run", "frames", "lost", "gt path m", "path err %", "ATE m", "ATE sim3 m",
            "sim3 scale", "endpoint m", "drift %", "offset px", "sigma px"]
CC_COLS = ["clip", "run", "input", "frames", "offset px", "sigma px", "upper px", "lower px",
           "total sigma px", "field rows px", "field columns px", "disparity", "rows", "verdict"]

def odo_row(runs, clip, mode):
    base = os.path.join(runs, "%s_%s" % (clip, mode))
    row = {"clip": clip, "run": mode}
    status = open(base + ".status").read().strip() if os.path.exists(base + ".status") else "missing"
    if status != "ok":
        row["frames"] = "FAIL (%s, see %s.log)" % (status, base)
        return row
    rep, se3, sim3 = load(base + ".json"), load(base + "_se3.json"), load(base + "_sim3.json")
    if rep is None or se3 is None or sim3 is None:
        row["frames"] = "FAIL (no JSON, see %s.log)" % base
        return row
    be = rep.get("backend") or {}
    gt_len = se3.get("path_length_m")
    est_len = path_length(base + ".txt")
    row.update({
        "frames": num(rep.get("frames"), "%d"),
        "lost": num(rep.get("lost_frames"), "%d"),
        "gt path m": num(gt_len, "%.2f"),
        "path err %": num(100.0 * (est_len / gt_len - 1.0) if gt_len else None, "%+.2f"),
        "ATE m": num(se3.get("ate_rmse_m"), "%.3f"),
        "ATE sim3 m": num(sim3.get("ate_rmse_m"), "%.3f"),
        "sim3 scale": num(sim3.get("ate_scale"), "%.4f"),
        "endpoint m": num(se3.get("endpoint_error_m"), "%.3f"),
        "drift %": num(se3.get("drift_pct"), "%.2f"),
        "offset px": num(be.get("disparity_offset_px"), "%+.3f"),
        "sigma px": num(be.get("disparity_offset_sigma_px"), "%.3f"),
    })
    return row

def cc_row(runs, clip):
    base = os.path.join(runs, "%s_calib-check" % clip)
    row = {"clip": clip, "run": "calib-check"}
    row["input"] = "converted" if os.path.exists(base + ".converted") else "as is"
    status = open(base + ".status").read().strip() if os.path.exists(base + ".status") else "missing"
    cc = load(base + ".json") if status == "ok" else None
    if cc is None:
        row["frames"] = "FAIL (%s, see %s.log)" % (status, base)
        return row
    row.update({
        "frames": num(cc.get("frames_used"), "%d"),
        "offset px": num(cc.get("disparity_offset_px"), "%+.3f"),
        "sigma px": num(cc.get("disparity_offset_sigma_px"), "%.3f"),
        "upper px": num(cc.get("disparity_offset_upper_half_px"), "%+.3f"),
        "lower px": num(cc.get("disparity_offset_lower_half_px"), "%+.3f"),
        "total sigma px": num(cc.get("disparity_offset_total_sigma_px"), "%.3f"),
        "field rows px": num(cc.get("disparity_field_rows_px"), "%+.2f"),
        "field columns px": num(cc.get("disparity_field_columns_px"), "%+.2f"),
        "disparity": cc.get("disparity_offset_check") or "-",
        "rows": cc.get("row_offset_check") or "-",
        "verdict": " ".join(str(cc.get("verdict") or "-").split()),
    })
    return row

def cells(line):
    # "| a | b \| c |" -> ["a", "b | c"]
    s = line.strip()
    if s.startswith("|"):
        s = s[1:]
    if s.endswith("|") and not s.endswith("\\|"):
        s = s[:-1]
    return [c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", s)]

def recorded(doc):
    # The tables (header "| clip | run | ...") of the last "## Real clips" section: {(clip, run): {col: value}}.
    try:
        with open(doc) as f:
            lines = f.read().splitlines()
    except OSError:
        return {}, None
    start = None
    for i, l in enumerate(lines):
        if re.match(r"^##\s+Real clips\b", l):
            start = i
    if start is None:
        return {}, None
    rec, opts = {}, None
    i = start + 1
    while i < len(lines) and not re.match(r"^##?\s", lines[i]):
        l = lines[i]
        m = re.search(r"<!--\s*real-clips options:\s*(.*?)\s*-->", l)
        if m:
            opts = m.group(1)
        if l.lstrip().startswith("|"):
            header = cells(l)
            i += 1
            if i < len(lines) and re.match(r"^\s*\|[\s:|-]+\|?\s*$", lines[i]):
                i += 1
            while i < len(lines) and lines[i].lstrip().startswith("|"):
                row = cells(lines[i])
                if len(header) >= 2 and [h.lower() for h in header[:2]] == ["clip", "run"] and len(row) >= 2:
                    rec[(row[0], row[1])] = dict(zip(header, row))
                i += 1
            continue
        i += 1
    return rec, opts

def escape(v):
    return str(v).replace("|", "\\|")

def table(cols, rows, rec, with_rec):
    out = []
    body = []
    for r in rows:
        line = []
        for c in cols:
            v = r.get(c, "-")
            if with_rec and c not in ("clip", "run"):
                old = rec.get((r["clip"], r["run"]), {}).get(c)
                if c == "verdict":
                    v = "%s (%s)" % (v, "= rec" if old == v else "rec: %s" % (old if old is not None else "-"))
                else:
                    v = "%s (rec %s)" % (v, old if old is not None else "-")
            line.append(escape(v))
        body.append(line)
    widths = [max([len(c)] + [len(b[k]) for b in body]) for k, c in enumerate(cols)]
    out.append("| " + " | ".join(c.ljust(w) for c, w in zip(cols, widths)) + " |")
    out.append("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for b in body:
        out.append("| " + " | ".join(v.ljust(w) for v, w in zip(b, widths)) + " |")
    return "\n".join(out)

def tables(runs, doc, opts, modes, record, stamp, calibrated):
    rec, rec_opts = recorded(doc)
    clips = ["06", "01", "01c"]
    runs_of = modes + ([m + "+cc" for m in modes] if calibrated else [])
    odo = [odo_row(runs, c, m) for c in clips for m in runs_of]
    cc = [cc_row(runs, c) for c in clips + ["raw"]]
    if not record:
        if not rec:
            sys.stderr.write("real-clips: no recorded figures in %s (no \"## Real clips\" table)\n" % doc)
        elif rec_opts is not None and rec_opts != opts:
            sys.stderr.write("real-clips: recorded with options '%s', this run '%s'\n" % (rec_opts, opts))
    if record:
        print("<!-- real-clips options: %s -->" % opts)
        print("Recorded %s; real-clips options: `%s`." % (stamp, opts))
        print()
    else:
        print("real-clips options: %s; each figure beside the last recorded one (docs/measurements.md)" % opts)
        print()
    print(table(ODO_COLS, odo, rec, not record))
    print()
    print(table(CC_COLS, cc, rec, not record))
    failed = [r for r in odo + cc if str(r.get("frames", "")).startswith("FAIL")]
    return 1 if failed else 0

cmd = sys.argv[1]
if cmd == "shift-calib":
    shift_calib(sys.argv[2], sys.argv[3], float(sys.argv[4]))
elif cmd == "convert-raw":
    convert_raw(sys.argv[2], sys.argv[3], sys.argv[4])
elif cmd == "tables":
    runs, doc, opts, modes, record, stamp, calibrated = sys.argv[2:9]
    sys.exit(tables(runs, doc, opts, modes.split(), record == "1", stamp, calibrated == "1"))
else:
    die("unknown helper %s" % cmd)
EOF
py() { python3 -c "$py_helpers" "$@"; }

# 01c: 01 with P1[0][2] raised by the correction, everything else symlinked to the shared folder.
clip_dir() {
  case "$1" in
    06|01) echo "$kitti/sequences/$1" ;;
    01c) echo "$out/clips/01c" ;;
    raw) echo "$raw_drive" ;;
  esac
}
gt_of() { case "$1" in 06) echo "$kitti/poses/06.txt" ;; 01|01c) echo "$kitti/poses/01.txt" ;; esac; }
mkdir -p "$out/clips/01c"
for entry in "$kitti/sequences/01"/*; do
  [[ $(basename "$entry") == calib.txt ]] || ln -s "$entry" "$out/clips/01c/$(basename "$entry")"
done
py shift-calib "$kitti/sequences/01/calib.txt" "$out/clips/01c/calib.txt" "$correction"

# One task: an odometry run with its two evaluations, or a calib-check. Writes NAME.status ("ok"
# or what failed) and NAME.log; never fails itself.
# With a third argument "cc", with the configuration the clip's calib-check wrote (it holds
# --config's options), as run MODE+cc.
odo_task() {
  local clip=$1 mode=$2 base=$out/runs/$1_$2 rc=0 args=("${common_args[@]}")
  if [[ ${3:-} == cc ]]; then
    base=$out/runs/$1_$2+cc
    args=(--config "$out/runs/${clip}_calib-check.yaml" "${extra_args[@]}")
  fi
  : >"$base.log"
  if [[ ${3:-} == cc && ! -f "$out/runs/${clip}_calib-check.yaml" ]]; then
    echo "no calib-check config" >"$base.status"; return 0
  fi
  "$bin" run --sequence "$(clip_dir "$clip")" --mode "$mode" "${args[@]}" --quiet \
    --output "$base.txt" --report "$base.json" >>"$base.log" 2>&1 || rc=$?
  if [[ $rc -ne 0 ]]; then echo "run rc $rc" >"$base.status"; return 0; fi
  for align in se3 sim3; do
    "$bin" eval --gt "$(gt_of "$clip")" --est "$base.txt" --align "$align" --json "${base}_$align.json" \
      >>"$base.log" 2>&1 || rc=$?
    if [[ $rc -ne 0 ]]; then echo "eval $align rc $rc" >"$base.status"; return 0; fi
  done
  echo ok >"$base.status"
}
cc_task() {
  local clip=$1 base=$out/runs/$1_calib-check rc=0 dir
  dir=$(clip_dir "$clip")
  : >"$base.log"
  "$bin" calib-check --sequence "$dir" "${common_args[@]}" --json "$base.json" --quiet \
    --write-config "$base.yaml" >>"$base.log" 2>&1 || rc=$?
  if [[ $clip == raw && $rc -eq 2 ]] && grep -q "not a sequence folder" "$base.log"; then
    echo "$me: stereovo does not read the raw layout; calib-check on a converted copy" >&2
    : >"$base.converted"
    rc=0
    py convert-raw "$raw_drive" "$raw_day/calib_cam_to_cam.txt" "$out/clips/raw" >>"$base.log" 2>&1 || rc=$?
    if [[ $rc -ne 0 ]]; then echo "conversion rc $rc" >"$base.status"; return 0; fi
    "$bin" calib-check --sequence "$out/clips/raw" "${common_args[@]}" --json "$base.json" --quiet \
      --write-config "$base.yaml" >>"$base.log" 2>&1 || rc=$?
  fi
  if [[ $rc -ne 0 ]]; then echo "calib-check rc $rc" >"$base.status"; return 0; fi
  echo ok >"$base.status"
}

tasks=()
for clip in 06 01 01c; do
  for m in "${mode_list[@]}"; do tasks+=("odo $clip $m"); done
done
for clip in 06 01 01c raw; do tasks+=("cc $clip"); done
# The calibrated runs need the calib-checks' configurations: a second round.
later=()
if [[ $calibrated -eq 1 ]]; then
  for clip in 06 01 01c; do
    for m in "${mode_list[@]}"; do later+=("odo $clip $m cc"); done
  done
fi
total=$((${#tasks[@]} + ${#later[@]}))

start=$SECONDS
echo "$me: $bin on $data, work dir $out, $total tasks, $jobs at a time" >&2
n=0
run_tasks() {
  local t kind clip m cc task what running=0
  for t in "$@"; do
    n=$((n + 1))
    read -r kind clip m cc <<<"$t"
    if [[ $kind == odo ]]; then
      task=(odo_task "$clip" "$m" "$cc"); what="run $m${cc:++cc}"
    else
      task=(cc_task "$clip"); what=calib-check
    fi
    echo "$me: [$n/$total] $clip $what ($((SECONDS - start)) s)" >&2
    if [[ $jobs -le 1 ]]; then
      "${task[@]}"
    else
      "${task[@]}" &
      running=$((running + 1))
      if [[ $running -ge $jobs ]]; then wait -n || true; running=$((running - 1)); fi
    fi
  done
  wait
}
run_tasks "${tasks[@]}"
[[ ${#later[@]} -gt 0 ]] && run_tasks "${later[@]}"
echo "$me: done in $((SECONDS - start)) s" >&2

config_name=default
[[ -n $config ]] && config_name=${config#"$root"/}
opts="correction=$correction config=$config_name modes=${mode_list[*]}"
opts+=" extra=${extra:-none}"
head=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)
dirty=$(git -C "$root" status --porcelain --untracked-files=no 2>/dev/null | head -c1)
stamp="$(date +%Y-%m-%d), repo at $head${dirty:+ (uncommitted changes)}, binary $bin"
py tables "$out/runs" "$root/docs/measurements.md" "$opts" "${mode_list[*]}" "$record" "$stamp" \
  "$calibrated"
