"""The cohort workflow's plain Python: the studies sheet, the per-study parameters, the PACS
query's study list and the summary tables. The Snakefile imports it; nothing here runs a rule.

Studies sheet (TSV, one header line, `#` lines and blank lines ignored):

    study  source  preset  seeds  start  end  findings

- study:    the study's id: a folder name of the results (letters, digits, `.`, `_`, `-`). For a
            PACS cohort the value of `pacs.key` (StudyInstanceUID or AccessionNumber).
- source:   folder cohorts: the volume file or DICOM folder, relative to `studies_dir`; empty for
            PACS cohorts (the study is retrieved).
- preset:   `viren-cli segment --preset` (air, lung-airway, cta).
- seeds:    X,Y,Z world LPS mm; several seeds separated by `;`.
- start, end: X,Y,Z of the centerline's ends.
- findings: optional, `X,Y,Z:CATEGORY[:NOTE]` as `viren-cli session --finding`, several separated
            by `;` (a note cannot hold `;` or a tab).

An empty cell takes the value of config `defaults` (a uniform protocol: every study the same
seeds and ends); the columns after `study` may be left out altogether.
"""

import csv
import json
import os
import re
import shlex
import sys

COLUMNS = ["study", "source", "preset", "seeds", "start", "end", "findings"]
STUDY_ID = r"[A-Za-z0-9][A-Za-z0-9._-]*"
# Folders of OUT that are not studies.
RESERVED = ("logs", "pacs")
_POINT = re.compile(r"^\s*[-+0-9.eE]+\s*,\s*[-+0-9.eE]+\s*,\s*[-+0-9.eE]+\s*$")
# The per-study steps in pipeline order: the file that says a step is done and its log's name.
STEPS = [
    ("pacs_get", "dicom"),
    ("segment", "segment.json"),
    ("centerline", "path.json"),
    ("profile", "profile.json"),
    ("coverage", "coverage.json"),
    ("session", "session.viren"),
    ("report", "report.json"),
    ("study_summary", "study.json"),
]


class SheetError(Exception):
    pass


def read_sheet(path):
    """Rows of the studies sheet as dicts (every column present, '' when empty), in order."""
    rows = []
    with open(path, newline="", encoding="utf-8") as f:
        lines = [l for l in f if l.strip() and not l.lstrip().startswith("#")]
    if not lines:
        return rows
    reader = csv.reader(lines, delimiter="\t", quoting=csv.QUOTE_NONE)
    header = [h.strip().lower() for h in next(reader)]
    unknown = [h for h in header if h not in COLUMNS]
    if "study" not in header or unknown:
        raise SheetError(
            f"{path}: the header must name 'study' and only {', '.join(COLUMNS)}"
            + (f" (unknown: {', '.join(unknown)})" if unknown else "")
        )
    seen = set()
    for n, cells in enumerate(reader, start=2):
        if len(cells) > len(header):
            raise SheetError(f"{path}: row {n} has {len(cells)} cells for {len(header)} columns")
        row = {c: "" for c in COLUMNS}
        row.update({h: v.strip() for h, v in zip(header, cells)})
        if not re.fullmatch(STUDY_ID, row["study"]) or row["study"] in RESERVED:
            raise SheetError(
                f"{path}: row {n}: study id '{row['study']}' is not [A-Za-z0-9][A-Za-z0-9._-]*"
                f" or is one of the result folder's own names ({', '.join(RESERVED)})"
            )
        if row["study"] in seen:
            raise SheetError(f"{path}: row {n}: study '{row['study']}' is listed twice")
        seen.add(row["study"])
        rows.append(row)
    return rows


def study_parameters(row, defaults):
    """The study's parameters: the row's cells, empty ones from `defaults`. Returns (params, why):
    why is '' when the study can run, else what is missing."""
    p = {c: (row.get(c) or str(defaults.get(c) or "")).strip() for c in COLUMNS}
    p["study"] = row["study"]
    missing = [c for c in ("preset", "seeds", "start", "end") if not p[c]]
    if missing:
        return p, "no " + ", ".join(missing) + " in the sheet or the config's defaults"
    bad = [s for s in split_list(p["seeds"]) + [p["start"], p["end"]] if not _POINT.match(s)]
    if bad:
        return p, "not a point X,Y,Z: " + "; ".join(bad)
    return p, ""


def split_list(text):
    return [s.strip() for s in text.split(";") if s.strip()]


def segment_args(p, extra):
    args = ["--preset", p["preset"]]
    for s in split_list(p["seeds"]):
        args += ["--seed", s.replace(" ", "")]
    return " ".join(shlex.quote(a) for a in args) + (" " + extra if extra else "")


def finding_args(p):
    return " ".join("--finding " + shlex.quote(f) for f in split_list(p["findings"]))


def pacs_matches(path, key):
    """The PACS query's studies ({id: StudyInstanceUID}) from `viren-cli pacs find`'s JSON list,
    the id being the match's `key` attribute, and the matches that cannot be an id."""
    with open(path, encoding="utf-8") as f:
        matches = json.load(f)
    if not isinstance(matches, list):
        raise SheetError(f"{path}: not a JSON list (viren-cli pacs find --level study)")
    studies, unusable = {}, []
    for m in matches:
        uid = str(m.get("StudyInstanceUID", "")).strip()
        ident = str(m.get(key, "")).strip()
        if uid and re.fullmatch(STUDY_ID, ident) and ident not in RESERVED:
            studies.setdefault(ident, uid)
        else:
            unusable.append(f"{uid or '?'}: {key} '{ident}' is not a usable study id")
    return studies, unusable


def _read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def study_record(out, study, p):
    """One study's summary (study.json) from its outputs; run when all of them are there."""
    base = os.path.join(out, study)
    seg = _read_json(os.path.join(base, "segment.json")) or {}
    path = _read_json(os.path.join(base, "path.json")) or {}
    prof = _read_json(os.path.join(base, "profile.json")) or {}
    rep = _read_json(os.path.join(base, "report.json")) or {}
    cov = _read_json(os.path.join(base, "coverage.json")) or {}
    stenoses = prof.get("stenoses", [])
    worst = max((s.get("diameter_stenosis_percent", 0) for s in stenoses), default=None)
    findings = split_list(p.get("findings", ""))
    return {
        "study": study,
        "status": "ok",
        "detail": "",
        "preset": seg.get("preset", p.get("preset", "")),
        "lower": seg.get("lower"),
        "upper": seg.get("upper"),
        "voxels": seg.get("voxels"),
        "volume_ml": seg.get("volume_ml"),
        "path_length_mm": path.get("length_mm"),
        "profile_samples": len(prof.get("samples", [])),
        "stenoses": len(stenoses),
        "max_diameter_stenosis_percent": worst,
        "coverage_seen_percent": cov.get("seen_percent"),
        "coverage_unseen_patches": len(cov.get("patches", [])) if cov else None,
        "coverage_review_seen_percent": (cov.get("review") or {}).get("seen_percent"),
        "findings": len(findings),
        "finding_categories": ";".join(f.split(":")[1] for f in findings if ":" in f),
        "key_images": rep.get("key_images_rendered"),
        "report": os.path.relpath(rep["output"], out) if rep.get("output") else "",
        "logs": os.path.join("logs", study),
    }


def _last_line(path):
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            lines = [l.strip() for l in f if l.strip()]
    except OSError:
        return ""
    errors = [l for l in lines if "error" in l.lower()]
    return (errors or lines or [""])[-1]


def study_status(out, study, steps):
    """A study without study.json: the first step whose output is missing, and whether it ran
    and failed (its log is there) or never ran."""
    for rule, name in STEPS:
        if rule not in steps or os.path.exists(os.path.join(out, study, name)):
            continue
        log = os.path.join(out, "logs", study, rule + ".log")
        if os.path.exists(log):
            return "failed", f"{rule} failed: {_last_line(log)} (log: {os.path.relpath(log, out)})"
        return "not run", f"{rule} did not run (a step before it or the run stopped; --keep-going)"
    return "not run", "study_summary did not run"


COLUMNS_OUT = [
    "study", "status", "detail", "preset", "lower", "upper", "voxels", "volume_ml",
    "path_length_mm", "profile_samples", "stenoses", "max_diameter_stenosis_percent",
    "coverage_seen_percent", "coverage_unseen_patches", "coverage_review_seen_percent",
    "findings", "finding_categories", "key_images", "report", "logs",
]


def replace_file(path, text):
    """Writes `path` through a temporary file in its folder and a rename: never half written."""
    tmp = f"{path}.part{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def write_summary(out, records, tsv, js):
    """cohort_summary.tsv (one row per study, COLUMNS_OUT) and cohort_summary.json ({studies,
    counts})."""
    def cell(v):
        if v is None:
            return ""
        if isinstance(v, float):
            return f"{v:.3f}"
        return str(v).replace("\t", " ").replace("\n", " ")

    lines = ["\t".join(COLUMNS_OUT)]
    lines += ["\t".join(cell(r.get(c)) for c in COLUMNS_OUT) for r in records]
    counts = {}
    for r in records:
        counts[r["status"]] = counts.get(r["status"], 0) + 1
    replace_file(tsv, "\n".join(lines) + "\n")
    replace_file(js, json.dumps({"studies": records, "counts": counts}, indent=2) + "\n")
    return counts


def skipped_record(study, status, detail):
    r = {c: None for c in COLUMNS_OUT}
    r.update({"study": study, "status": status, "detail": detail, "logs": ""})
    return r


def main(argv):
    """Command line of the two summary rules (a shell step is much quicker to start than a
    Snakemake `run:` block, and runs the same on a cluster node):
      cohort.py study OUT STUDY PARAMS_JSON OUTPUT          one study's study.json
      cohort.py summary OUT TSV JSON SKIPPED_JSON STUDY_JSON...   the cohort's tables
    """
    if len(argv) >= 5 and argv[0] == "study":
        out, study, params, output = argv[1:5]
        record = study_record(out, study, json.loads(params))
        replace_file(output, json.dumps(record, indent=2) + "\n")
        return 0
    if len(argv) >= 5 and argv[0] == "summary":
        out, tsv, js, skipped = argv[1:5]
        records = []
        for f in argv[5:]:
            with open(f, encoding="utf-8") as fh:
                records.append(json.load(fh))
        records += json.loads(skipped)
        counts = write_summary(out, records, tsv, js)
        print(f"cohort summary: {counts} -> {tsv}")
        return 0
    print(main.__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
