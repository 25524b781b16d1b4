#!/bin/bash
# The cohort workflow's PACS source against Debian's Orthanc: two synthetic colon studies
# (viren-cli phantom colon, written as CT series by write_dicom_series.py) stored with
# `viren-cli pacs store` into an Orthanc on free ports with a temporary configuration; the
# workflow's pacs_find checkpoint (`pacs find --level study`), `pacs get` per study, keyed by
# accession number with the seeds and ends from the sheet, then the pipeline and the summary
# (a sheet row the query does not return is "missing"); a rerun has nothing to do.
#   cohort_pacs_test.sh VIREN_CLI WORKFLOW_DIR
# Exit 77 (CTest SKIP_RETURN_CODE) without snakemake, Orthanc or viren-cli's pacs command.
set -u
cli=$1
wf=$2
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
skip() {
  echo "SKIP: $*"
  exit 77
}
command -v snakemake >/dev/null 2>&1 || skip "snakemake is not installed (Debian: apt install snakemake)"
orthanc=$(command -v Orthanc || ls /usr/sbin/Orthanc 2>/dev/null) || skip "Orthanc is not installed (Debian: apt install orthanc)"
[ -x "$cli" ] || fail "viren-cli not built: $cli"
"$cli" pacs --help >/dev/null 2>&1 || skip "this viren-cli has no pacs command (the dicomnet plugin)"
run_dir=$(mktemp -d "${TMPDIR:-/tmp}/viren-cohort-pacs.XXXXXX") || fail "mktemp"
orthanc_pid=
cleanup() {
  if [ -n "$orthanc_pid" ]; then
    kill "$orthanc_pid" 2>/dev/null
    wait "$orthanc_pid" 2>/dev/null
  fi
  rm -rf "$run_dir"
}
trap cleanup EXIT
cd "$run_dir" || fail "cd $run_dir"
# Orthanc's HTTP and DICOM ports, and the port its entry for our AE title names (no one listens
# there: the workflow retrieves by C-GET).
read -r http_port dicom_port own_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(3)]
for x in s:
    x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
[ -n "$own_port" ] || fail "no free ports"
mkdir db
cat >orthanc.json <<JSON
{"Name": "VirEnCohortTest", "StorageDirectory": "$run_dir/db", "IndexDirectory": "$run_dir/db",
 "RemoteAccessAllowed": false, "AuthenticationEnabled": false, "HttpServerEnabled": true,
 "HttpPort": $http_port, "DicomServerEnabled": true, "DicomAet": "COHORTPACS",
 "DicomPort": $dicom_port, "DicomCheckCalledAet": true, "DicomCheckModalityHost": false,
 "DicomAlwaysAllowEcho": true, "DicomAlwaysAllowStore": true,
 "DicomModalities": {"viren": ["VIREN", "127.0.0.1", $own_port]}, "Plugins": []}
JSON
"$orthanc" orthanc.json >orthanc.log 2>&1 &
orthanc_pid=$!
node=(--host 127.0.0.1 --port "$dicom_port" --called-aet COHORTPACS --calling-aet VIREN --timeout 5)
for _ in $(seq 40); do
  "$cli" pacs echo "${node[@]}" >/dev/null 2>&1 && break
  kill -0 "$orthanc_pid" 2>/dev/null || { cat orthanc.log; fail "Orthanc exited"; }
  sleep 0.5
done
"$cli" pacs echo "${node[@]}" >/dev/null 2>&1 || { cat orthanc.log; fail "Orthanc does not answer"; }
# Two studies (80 x 80 x 60 and 72 x 72 x 56 voxels); lumen points as in cohort_workflow_test.sh.
"$cli" phantom colon --size 80,80,60 --seed 21 -o a.nrrd >/dev/null 2>&1 || fail "phantom a"
"$cli" phantom colon --size 72,72,56 --seed 22 -o b.nrrd >/dev/null 2>&1 || fail "phantom b"
uid=1.2.826.0.1.3680043.10.999
python3 "$here/write_dicom_series.py" a.nrrd dicom_a $uid.1 $uid.1.1 ACC0001 P001 || fail "series a"
python3 "$here/write_dicom_series.py" b.nrrd dicom_b $uid.2 $uid.2.1 ACC0002 P002 || fail "series b"
"$cli" pacs store "${node[@]}" dicom_a dicom_b >store.log 2>&1 || { cat store.log; fail "pacs store"; }
tab=$'\t'
{
  echo "study${tab}preset${tab}seeds${tab}start${tab}end${tab}findings"
  echo "ACC0001${tab}${tab}0.0,14.3,0.0${tab}4.2,-16.3,-24.9${tab}-4.2,-16.3,24.9${tab}"
  echo "ACC0002${tab}air${tab}0.0,12.9,0.0${tab}3.8,-14.7,-23.7${tab}-3.8,-14.7,23.7${tab}0.0,12.9,0.0:polyp:check"
  echo "ACC9999${tab}air${tab}0,0,0${tab}1,1,1${tab}2,2,2${tab}"
} >sheet.tsv
cat >config.yaml <<YAML
viren_cli: $cli
source: pacs
studies: sheet.tsv
defaults: {preset: air}
report: {format: html}
pacs:
  host: 127.0.0.1
  port: $dicom_port
  called_aet: COHORTPACS
  calling_aet: VIREN
  key: AccessionNumber
  query: {modality: CT, study_date: 20260101-20261231}
YAML
smk() {
  snakemake -s "$wf/Snakefile" --directory "$run_dir" --configfile config.yaml \
    --profile "$wf/profiles/local" --cores 2
}
start=$(date +%s.%N)
smk >run.log 2>&1 || { cat run.log; fail "snakemake exited non-zero"; }
echo "two-study PACS run: $(echo "$(date +%s.%N) - $start" | bc) s wall (--cores 2)"
[ "$(ls results/ACC0001/dicom | wc -l)" = 60 ] || fail "ACC0001: not 60 instances retrieved"
[ "$(ls results/ACC0002/dicom | wc -l)" = 56 ] || fail "ACC0002: not 56 instances retrieved"
python3 - <<'PY' || { cat run.log; fail "summary"; }
import csv, json
found = json.load(open("results/pacs/studies.json"))
assert sorted(m["AccessionNumber"] for m in found) == ["ACC0001", "ACC0002"], found
rows = {r["study"]: r for r in csv.DictReader(open("results/cohort_summary.tsv"), delimiter="\t")}
assert sorted(rows) == ["ACC0001", "ACC0002", "ACC9999"], sorted(rows)
for s in ("ACC0001", "ACC0002"):
    r = rows[s]
    assert r["status"] == "ok", r
    assert float(r["volume_ml"]) > 20 and float(r["path_length_mm"]) > 60, r
    assert r["report"] == f"{s}/report.html", r
assert rows["ACC0002"]["findings"] == "1", rows["ACC0002"]
assert rows["ACC9999"]["status"] == "missing", rows["ACC9999"]
assert "not among the PACS query's matches" in rows["ACC9999"]["detail"], rows["ACC9999"]
print("summary:", [(s, r["status"], r["volume_ml"], r["path_length_mm"]) for s, r in sorted(rows.items())])
PY
smk >rerun.log 2>&1 || { cat rerun.log; fail "rerun exited non-zero"; }
grep -q "Nothing to be done" rerun.log || { cat rerun.log; fail "the rerun did something"; }
echo "PASS: PACS query, retrieve of two studies, pipeline and summary; rerun with nothing to do"
