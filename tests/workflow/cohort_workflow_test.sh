#!/bin/bash
# The cohort workflow (packaging/workflows/cohort) on three synthetic colon studies (viren-cli
# phantom colon, three sizes, noise seeds and file formats, one with a finding).
#   cohort_workflow_test.sh VIREN_CLI WORKFLOW_DIR run     complete run: every output, a summary
#       of three "ok" rows; a rerun has nothing to do; a study that fails and one whose source is
#       missing get their rows ("failed" with the step and log, "missing") and the done studies
#       are not redone; without those two rows the summary is whole again
#   cohort_workflow_test.sh VIREN_CLI WORKFLOW_DIR resume  the run killed (SIGKILL, the whole
#       process group) midway: no partial output is left looking done; --unlock and a rerun
#       complete it without redoing the finished steps; a third run has nothing to do
# Exit 77 (CTest SKIP_RETURN_CODE) without snakemake.
set -u
cli=$1
wf=$2
mode=${3:-run}
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
command -v snakemake >/dev/null 2>&1 || {
  echo "SKIP: snakemake is not installed (Debian: apt install snakemake)"
  exit 77
}
[ -x "$cli" ] || fail "viren-cli not built: $cli"
run_dir=$(mktemp -d "${TMPDIR:-/tmp}/viren-cohort-$mode.XXXXXX") || fail "mktemp"
trap 'rm -rf "$run_dir"' EXIT
cd "$run_dir" || fail "cd $run_dir"
mkdir studies
# Lumen points of `phantom colon` (modules/io/logic/Phantoms.cpp, colonLayout): the centre curve
# at t = 0.5 (seed) and t = 0.04 / 0.96 (path ends) for each grid's scale (1 x 1 x 1.5 mm voxels).
"$cli" phantom colon --size 96,96,72 --seed 11 -o studies/s01.nrrd >/dev/null 2>&1 || fail "phantom 1"
"$cli" phantom colon --size 88,88,64 --seed 12 -o studies/s02.nii.gz >/dev/null 2>&1 || fail "phantom 2"
"$cli" phantom colon --size 80,80,60 --seed 13 -o studies/s03.mha >/dev/null 2>&1 || fail "phantom 3"
tab=$'\t'
{
  echo "# three synthetic colon studies"
  echo "study${tab}source${tab}preset${tab}seeds${tab}start${tab}end${tab}findings"
  echo "S01${tab}s01.nrrd${tab}air${tab}0.0,17.2,0.0${tab}5.0,-19.6,-29.9${tab}-5.0,-19.6,29.9${tab}0.0,17.2,0.0:polyp:test finding"
  echo "S02${tab}s02.nii.gz${tab}${tab}0.0,15.3,0.0;18.6,0.0,-12.9${tab}4.5,-17.4,-26.6${tab}-4.5,-17.4,26.6${tab}"
  echo "S03${tab}s03.mha${tab}air${tab}0.0,14.3,0.0${tab}4.2,-16.3,-24.9${tab}-4.2,-16.3,24.9"
} >studies/studies.tsv
cat >config.yaml <<YAML
viren_cli: $cli
outdir: results
source: folder
studies: studies/studies.tsv
defaults:
  preset: air
report:
  format: html
options:
  coverage: "--size 128 --step-mm 2"
YAML
smk() {
  snakemake -s "$wf/Snakefile" --directory "$run_dir" --configfile config.yaml \
    --profile "$wf/profiles/local" --cores 2 "$@"
}
outputs=(lumen.seg.nrrd segment.json path.json profile.json coverage.json session.viren report.html report.json study.json)
check_complete() {
  for s in S01 S02 S03; do
    for f in "${outputs[@]}"; do
      [ -s "results/$s/$f" ] || fail "missing results/$s/$f"
    done
    for r in segment centerline profile coverage session report; do
      [ -f "results/logs/$s/$r.log" ] || fail "missing log results/logs/$s/$r.log"
    done
  done
  [ -s results/cohort_summary.json ] || fail "no cohort_summary.json"
  python3 - <<'PY' || fail "cohort summary"
import csv, json, sys
rows = list(csv.DictReader(open("results/cohort_summary.tsv"), delimiter="\t"))
assert [r["study"] for r in rows] == ["S01", "S02", "S03"], [r["study"] for r in rows]
for r in rows:
    assert r["status"] == "ok", r
    assert float(r["volume_ml"]) > 20, r
    assert float(r["path_length_mm"]) > 60, r
    assert int(r["profile_samples"]) > 60, r
    assert 50 < float(r["coverage_seen_percent"]) < 100, r
    assert float(r["coverage_review_seen_percent"]) >= float(r["coverage_seen_percent"]), r
    assert r["report"] == f"{r['study']}/report.html", r
s = json.load(open("results/cohort_summary.json"))
assert s["counts"] == {"ok": 3}, s["counts"]
assert rows[0]["findings"] == "1" and rows[0]["finding_categories"] == "polyp", rows[0]
assert rows[1]["findings"] == "0" and rows[1]["preset"] == "air", rows[1]
assert int(rows[0]["key_images"]) > 0, rows[0]
print("summary:", [(r["study"], r["volume_ml"], r["path_length_mm"], r["stenoses"]) for r in rows])
PY
}
nothing_to_do() {
  smk >rerun.log 2>&1 || { cat rerun.log; fail "rerun exited $?"; }
  grep -q "Nothing to be done" rerun.log || { cat rerun.log; fail "the rerun did something"; }
}

if [ "$mode" = run ]; then
  start=$(date +%s.%N)
  smk >run.log 2>&1 || { cat run.log; fail "snakemake exited non-zero"; }
  echo "three-study run: $(echo "$(date +%s.%N) - $start" | bc) s wall (--cores 2)"
  check_complete
  nothing_to_do
  # A study whose seed is in the wall (segment exits 2) and one without its file: the run goes
  # on (keep-going) and exits non-zero; the summary names both; done studies are not redone.
  echo "S04${tab}s01.nrrd${tab}air${tab}0,0,0${tab}1,1,1${tab}2,2,2" >>studies/studies.tsv
  echo "S05${tab}absent.nrrd${tab}air${tab}0,0,0${tab}1,1,1${tab}2,2,2" >>studies/studies.tsv
  if smk >fail.log 2>&1; then cat fail.log; fail "a failed study did not fail the run"; fi
  [ "$(grep -c '^rule segment:' fail.log)" = 1 ] || { cat fail.log; fail "done studies redone"; }
  python3 - <<'PY' || { cat fail.log; fail "summary of the failed run"; }
import csv
rows = {r["study"]: r for r in csv.DictReader(open("results/cohort_summary.tsv"), delimiter="\t")}
assert sorted(rows) == ["S01", "S02", "S03", "S04", "S05"], sorted(rows)
assert all(rows[s]["status"] == "ok" for s in ("S01", "S02", "S03")), rows
assert rows["S04"]["status"] == "failed", rows["S04"]
assert "segment failed" in rows["S04"]["detail"] and "logs/S04/segment.log" in rows["S04"]["detail"], rows["S04"]
assert "outside" in rows["S04"]["detail"], rows["S04"]
assert rows["S05"]["status"] == "missing" and "not found" in rows["S05"]["detail"], rows["S05"]
print("failed run summary:", {s: (r["status"], r["detail"]) for s, r in rows.items() if s in ("S04", "S05")})
PY
  # The two rows taken out again: the incomplete summary is out of date, the complete one comes
  # back without a study being redone.
  sed -i '/^S0[45]/d' studies/studies.tsv
  smk >fixed.log 2>&1 || { cat fixed.log; fail "the run after the fix exited non-zero"; }
  grep -q "^rule segment:" fixed.log && { cat fixed.log; fail "a study was redone"; }
  grep -Eq "^(local)?rule cohort_summary:" fixed.log || { cat fixed.log; fail "the summary was not rewritten"; }
  check_complete
  nothing_to_do
  echo "PASS: complete run, rerun with nothing to do, a failed and a missing study in the summary, whole again without them"
  exit 0
fi

[ "$mode" = resume ] || fail "mode: run or resume, not $mode"
setsid bash -c 'exec "$@"' smk snakemake -s "$wf/Snakefile" --directory "$run_dir" \
  --configfile config.yaml --profile "$wf/profiles/local" --cores 2 >killed.log 2>&1 &
pid=$!
# Kill when the first study has its path and none has its report: midway.
for _ in $(seq 600); do
  ls results/*/path.json >/dev/null 2>&1 && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.05
done
kill -KILL -- "-$pid" 2>/dev/null || { cat killed.log; fail "the run ended before the kill"; }
wait "$pid" 2>/dev/null
sleep 0.2
[ -e results/cohort_summary.tsv ] && fail "the killed run has a summary"
done_before=$(ls results/*/*.json results/*/*.nrrd results/*/*.viren 2>/dev/null | wc -l)
[ "$done_before" -gt 0 ] || fail "nothing was done before the kill"
# What is there is whole: JSON parses, masks read, sessions are whole zip files.
for f in results/*/*.json; do
  [ -e "$f" ] || continue
  python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$f" || fail "partial $f"
done
for f in results/*/*.nrrd; do
  [ -e "$f" ] || continue
  "$cli" info "$f" >/dev/null 2>&1 || fail "partial $f"
done
for f in results/*/*.viren; do
  [ -e "$f" ] || continue
  python3 -c 'import zipfile,sys; assert zipfile.ZipFile(sys.argv[1]).testzip() is None' "$f" ||
    fail "partial $f"
done
smk --unlock >unlock.log 2>&1 || { cat unlock.log; fail "unlock"; }
smk >resume.log 2>&1 || { cat resume.log; fail "the resumed run exited non-zero"; }
jobs_resumed=$(grep -Ec "^(local)?rule " resume.log)
# 23 jobs in a whole run (6 steps and study.json for 3 studies, the summary, all).
[ "$jobs_resumed" -lt 23 ] || { cat resume.log; fail "the resumed run redid finished steps"; }
check_complete
nothing_to_do
echo "PASS: killed with $done_before outputs done, resumed with $jobs_resumed jobs, then nothing to do"
