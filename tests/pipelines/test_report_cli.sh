#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `regolith report` end to end: the folders and files it writes, the numbers in report.json
# against M14 (v_esc 16.5 cm/s and 9.71 m/s to 0.5 %, v_s of jutzi2010.csv to 1 %, rise times
# 2.8 h, 27.8 h, 92 min, 15.3 h to 1 %), the figures decode and are not blank, and malformed
# input (command line and CSV) gives a clear message and exit code 2, a write failure exit 1.
# usage: test_report_cli.sh REGOLITH PNG_CHECK SOURCE_ROOT
set -u
regolith=$1 png_check=$2 src=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n_fail=0
fail() { echo "FAIL: $*" >&2; n_fail=$((n_fail + 1)); }

# expect CODE PATTERN ARGS...: exit code CODE and stderr matching PATTERN (grep -E).
expect() {
  local code=$1 pattern=$2
  shift 2
  "$regolith" report "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ "$rc" -ne "$code" ]; then
    fail "report $* exited $rc, want $code; stderr: $(cat "$tmp/err")"
  elif [ -n "$pattern" ] && ! grep -Eq -- "$pattern" "$tmp/err"; then
    fail "report $*: stderr lacks /$pattern/: $(cat "$tmp/err")"
  else
    echo "ok: report $* -> $rc $(head -c 300 "$tmp/err")"
  fi
}

# --help
"$regolith" report --help >"$tmp/help" 2>&1 || fail "--help exited non-zero"
grep -q "regolith report itokawa eros" "$tmp/help" || fail "--help has no example"
grep -q "exit codes" "$tmp/help" || fail "--help does not give the exit codes"

# --list: the known bodies and sets, with the Jutzi sets shown as lacking constants.
"$regolith" report --list >"$tmp/list" 2>&1 || fail "--list exited non-zero"
grep -Eq "jutzi2010-porous +UNCONFIRMED +no constants" "$tmp/list" || fail "--list does not show the Jutzi status"
grep -Eq "itokawa .*v_esc = 16.5 cm/s" "$tmp/list" || fail "--list does not show Itokawa's v_esc"

# The main job.
"$regolith" report itokawa eros -o "$tmp/r" >"$tmp/out" 2>"$tmp/err" || fail "report itokawa eros failed: $(cat "$tmp/err")"
cat "$tmp/out"
for b in itokawa eros; do
  for f in report.html report.json fig13_critical_speed.png rise_time.png; do
    [ -s "$tmp/r/$b/$f" ] || fail "$b/$f missing or empty"
  done
  grep -q 'src="fig13_critical_speed.png"' "$tmp/r/$b/report.html" || fail "$b: html lacks figure 13"
  grep -q 'src="rise_time.png"' "$tmp/r/$b/report.html" || fail "$b: html lacks the rise chart"
  grep -q 'ba99-basalt' "$tmp/r/$b/report.html" || fail "$b: html does not name the set"
  grep -q 'stand-in' "$tmp/r/$b/report.html" || fail "$b: html does not say the set is a stand-in"
  # issue 13: cite only what a reader can open, units on every number, plain ISO 8601 stamps,
  # and say what the rise speeds are based on (before: "physics.md 10.4", "(rho 2.7)", a bare
  # "[s]" column, "...Z UTC", nothing about the rise speeds' source)
  ! grep -q 'physics\.md' "$tmp/r/$b/report.html" || fail "$b: html cites physics.md, not in the repository"
  grep -q 'seismic/README.md' "$tmp/r/$b/report.html" || fail "$b: html does not cite seismic/README.md"
  ! grep -q 'rho 2\.7)' "$tmp/r/$b/report.html" || fail "$b: a density without its unit"
  grep -q '<th>rise time \[s\]</th>' "$tmp/r/$b/report.html" || fail "$b: the rise time column has no name"
  grep -Eq '<time datetime="[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9:]{8}Z">' "$tmp/r/$b/report.html" || fail "$b: no ISO 8601 time stamp"
  ! grep -q 'Z UTC' "$tmp/r/$b/report.html" || fail "$b: 'Z UTC' in the time stamp"
  grep -q 'id="rise-basis"' "$tmp/r/$b/report.html" && grep -q 'not</b> taken from a run' "$tmp/r/$b/report.html" || fail "$b: the page does not say what the rise speeds are based on"
  grep -q 'UNCONFIRMED' "$tmp/r/$b/report.html" || fail "$b: html does not give the Jutzi status"
  if grep -Eq '(src|href)="(https?:)?//' "$tmp/r/$b/report.html"; then fail "$b: html refers to the network"; fi
done
"$png_check" --min-ink 0.02 --min-colours 8 --min-size 1000x600 "$tmp"/r/*/*.png || fail "a figure does not decode or is blank"

python3 - "$tmp/r" <<'PY' || n_fail=$((n_fail + 1))
import json, sys
root = sys.argv[1]
bad = 0
def near(what, got, want, rtol):
    global bad
    err = abs(got - want) / abs(want)
    print(f"measure: {what} = {got:.6g} (want {want:.6g}, rel err {err:.2g}, tol {rtol})")
    if err > rtol:
        print(f"FAIL: {what}", file=sys.stderr); bad += 1
ito = json.load(open(f"{root}/itokawa/report.json"))
eros = json.load(open(f"{root}/eros/report.json"))
near("Itokawa v_esc [cm/s]", ito["body"]["escape_speed_cm_s"], 16.5, 0.005)
near("Eros v_esc [cm/s]", eros["body"]["escape_speed_cm_s"], 971.0, 0.005)
for rep, vals in ((ito, (15.4, 25.4)), (eros, (147.0, 190.0))):
    for imp, want in zip(rep["impacts"], vals):
        near(f'{rep["body"]["key"]} v_s at {imp["v_imp_cm_s"]/1e5:g} km/s [cm/s]', imp["v_s_cm_s"], want, 0.01)
for rep, vals in ((ito, (2.8 * 3600, 27.8 * 3600)), (eros, (92 * 60, 15.3 * 3600))):
    for r, want in zip(rep["rise_times"], vals):
        near(f'{rep["body"]["key"]} rise time {r["depth_cm"]:g} cm at {r["rise_speed_cm_s"]:g} cm/s [s]', r["rise_time_s"], want, 0.01)
for rep in (ito, eros):
    ok = (rep["disruption_set"]["name"] == "ba99-basalt"
          and rep["disruption_set"]["stands_in_for"] == "jutzi2010-porous"
          and rep["stands_in_for_set"]["status"] == "UNCONFIRMED"
          and rep["stands_in_for_set"]["rows"][0]["Q0_erg_g"] is None
          and rep["eta"] == 1e-4
          and [g["d_s_cm"] for g in rep["grain_conditions"]] == [1, 10, 100]
          and rep["body"]["radius_rule"] == "mean_semiaxes"
          and len(rep["verdict"]) > 200)
    if not ok:
        print(f'FAIL: {rep["body"]["key"]}: report.json structure', file=sys.stderr); bad += 1
    g = rep["body"]["gravity_cm_s2"]
    for gc in rep["grain_conditions"]:
        near(f'{rep["body"]["key"]} v_c(d_s={gc["d_s_cm"]:g} cm)', gc["v_c_cm_s"], (gc["d_s_cm"] * g) ** 0.5, 1e-12)
# M14: at 5 km/s Itokawa's v_s is slightly above v_esc, Eros's below.
if not (ito["impacts"][1]["below_escape"] is False and eros["impacts"][1]["below_escape"] is True):
    print("FAIL: escape comparison", file=sys.stderr); bad += 1
sys.exit(1 if bad else 0)
PY

# Options that change the numbers: a rise law (as the scaling pipeline will feed), eta, grains.
"$regolith" report eros -o "$tmp/law" --rise-law 0.114,0.5 --depth 1km --eta 3e-4 --grain 2cm >/dev/null 2>"$tmp/err" || fail "report with options failed: $(cat "$tmp/err")"
python3 - "$tmp/law/eros/report.json" <<'PY' || n_fail=$((n_fail + 1))
import json, sys
r = json.load(open(sys.argv[1]))
g = r["body"]["gravity_cm_s2"]
law = [x for x in r["rise_times"] if x["m14_quoted_s"] is None]
ok = (len(law) == 1 and abs(law[0]["rise_speed_cm_s"] - 0.114 * g ** 0.5) < 1e-12 * law[0]["rise_speed_cm_s"]
      and law[0]["depth_cm"] == 1e5 and r["eta"] == 3e-4 and r["grain_conditions"][0]["d_s_cm"] == 2)
print("measure: rise law speed on Eros =", law[0]["rise_speed_cm_s"] if law else None, "cm/s")
sys.exit(0 if ok else 1)
PY

# A user body from the command line, and from a file.
expect 0 "" --body "name=Dimorphos,a_m=177,b_m=174,c_m=116,density_g_cm3=2.4" -o "$tmp/u"
[ -s "$tmp/u/dimorphos/report.json" ] || fail "user body report missing"
cat >"$tmp/mine.csv" <<'CSV'
key,name,a_cm,b_cm,c_cm,radius_cm,radius_rule,mass_g,density_g_cm3,status,source
rocky,Rocky,,,,5e4,given,1e15,1.9,INFERRED,my notes
CSV
expect 0 "" rocky --bodies "$tmp/mine.csv" -o "$tmp/u"
[ -s "$tmp/u/rocky/report.html" ] || fail "file body report missing"

# Malformed input: exit 2 with a message that says what is wrong.
expect 2 "name at least one body"
expect 2 "unknown body 'vesta' \(known bodies: itokawa, eros, moon, ceres, sylvia, earth" vesta -o "$tmp/x"
expect 2 "eta must be a number in \(0, 1\]" itokawa --eta 2 -o "$tmp/x"
expect 2 "eta must be a number in \(0, 1\]" itokawa --eta 0 -o "$tmp/x"
expect 2 "eta must be a number" itokawa --eta abc -o "$tmp/x"
expect 2 "grain must be a positive length" itokawa --grain -1cm -o "$tmp/x"
expect 2 "depth must be a positive length" itokawa --depth 10parsec -o "$tmp/x"
expect 2 "rise-fraction must be in \(0, 1\]" itokawa --rise-fraction 1.5 -o "$tmp/x"
expect 2 "rise-law needs C,BETA" itokawa --rise-law 0.1 -o "$tmp/x"
expect 2 "unknown option '--colour'" itokawa --colour red
expect 2 "option --set needs a value" itokawa --set
expect 2 "jutzi2010-porous' has no constants yet \(status UNCONFIRMED\); usable sets: ba99-basalt" itokawa --set jutzi2010-porous -o "$tmp/x"
expect 2 "unknown disruption-threshold set 'nope'" itokawa --set nope -o "$tmp/x"
expect 2 "radius_m must be > 0" --body "name=x,radius_m=-1,mass_kg=1" -o "$tmp/x"
expect 2 "unknown radius rule" itokawa --radius-rule mean -o "$tmp/x"
cat >"$tmp/bad.csv" <<'CSV'
key,name,a_cm,b_cm,c_cm,radius_cm,radius_rule,mass_g,density_g_cm3,status,source
rocky,Rocky,,,,5e4,given,1e15x,1.9,INFERRED,my notes
CSV
expect 2 "bad.csv:2: column 8 \(mass_g\): expected a finite number, got '1e15x'" itokawa --bodies "$tmp/bad.csv" -o "$tmp/x"
mkdir -p "$tmp/data"
cp "$src"/data/*.csv "$tmp/data/"
sed -i 's/^ba99-basalt,basalt,5,9.0e7,/ba99-basalt,basalt,5,9.0e7x,/' "$tmp/data/disruption_thresholds.csv"
expect 2 "disruption_thresholds.csv:[0-9]+: column 4 \(Q0_erg_g\): expected a finite number" itokawa --data "$tmp/data" -o "$tmp/x"
expect 2 "cannot open" itokawa --data "$tmp/nowhere" -o "$tmp/x"
[ ! -e "$tmp/x" ] || fail "a refused run wrote output"

# A run error: the output folder cannot be made (a file is in the way): exit 1.
touch "$tmp/file"
expect 1 "cannot create the folder" itokawa -o "$tmp/file/sub"

# A run error: PLplot finds no drivers (an empty driver folder): exit 1 with the reason.
mkdir -p "$tmp/nodrv"
PLPLOT_DRV_DIR="$tmp/nodrv" expect 1 "plotting failed|pngcairo driver is not installed" itokawa -o "$tmp/nd" </dev/null

if [ "$n_fail" -ne 0 ]; then
  echo "$n_fail failure(s)"
  exit 1
fi
echo "all report_cli checks passed"
