# Example configuration of the cohort workflow (copy it into the run folder and edit):
#   snakemake -s packaging/workflows/cohort/Snakefile --directory RUN --configfile RUN/config.yaml \
#       --profile packaging/workflows/cohort/profiles/local --cores 4
# Relative paths are relative to the run folder (--directory).

# viren-cli to run: on PATH, or the build's bin/viren-cli.
viren_cli: viren-cli

# Where the results go: OUT/STUDY/{lumen.seg.nrrd, segment.json, path.json, profile.json,
# session.viren, report.pdf, report.json, study.json}, OUT/logs/STUDY/RULE.log and
# OUT/cohort_summary.tsv / .json.
outdir: results

# folder: the studies of the sheet, each a volume file or DICOM folder (column `source`, relative
# to studies_dir). pacs: the studies a C-FIND returns (the `pacs` block), retrieved by C-GET.
source: folder

# The studies sheet (TSV: study, source, preset, seeds, start, end, findings; see
# studies.example.tsv). Optional for a PACS cohort with a uniform protocol (defaults below).
studies: studies.tsv
# Base folder of the sheet's relative sources (default: the sheet's folder).
# studies_dir: /data/screening

# What an empty cell of the sheet (or a PACS study without a row) takes. Points are world LPS mm.
defaults:
  preset: air            # viren-cli segment --preset: air, lung-airway, cta
  # seeds: "0,17,0"      # X,Y,Z[;X,Y,Z...]
  # start: "5,-20,-30"
  # end: "-5,-20,30"
  # findings: ""

# Extra options per command, appended as they are.
options:
  segment: ""           # e.g. --max-distance 150 (leak guard) or --fill-holes
  centerline: ""
  profile: ""
  coverage: ""           # e.g. --size 128 --step-mm 2 (faster), --directions forward
  session: ""            # e.g. --embed: the session carries its volume
  report: ""             # e.g. --anonymize
  pacs_get: ""           # e.g. --move --port-in 11112

report:
  enabled: true
  format: pdf            # pdf, html or dcm (Encapsulated PDF + key images as Secondary Capture)

# Threads per rule (Snakemake schedules by them; the Slurm profile asks for them as CPUs).
threads:
  centerline: 1

# PACS cohort (source: pacs): `viren-cli pacs find ... --level study` once (a checkpoint; delete
# OUT/pacs/studies.json or --forcerun pacs_find to query again), then `viren-cli pacs get --study
# UID` per match. `key`: the attribute of a match that is its study id and the sheet's `study`
# column: StudyInstanceUID or AccessionNumber.
pacs:
  host: pacs.example.org
  port: 104
  called_aet: PACS
  calling_aet: VIREN
  key: StudyInstanceUID
  query:                 # the options of `viren-cli pacs find`
    modality: CT
    # study_date: 20260101-20261231
    # patient_name: "DOE*"
    # patient_id: ""
    # accession: ""      # AccessionNumber
