#!/bin/bash
# Crash recovery end to end (issue 14): `viren` opens a phantom and loads a label map (an edit
# through the undo stack, so the study has unsaved work); with the autosave shortened to a second
# (VIREN_AUTOSAVE_SECONDS) it writes a recovery file into the recovery folder
# (VIREN_RECOVERY_DIR); the process is killed with SIGKILL; a second start with --recover takes
# the orphaned recovery without asking and must hold the volume and the label map; its clean exit
# removes the recovery files.
# Usage: session_recovery_test.sh CLI VIREN WORK   (needs a display: Xvfb in the test runs)
set -u
CLI=$1 VIREN=$2 WORK=$3
rm -rf "$WORK"
mkdir -p "$WORK/recovery"
cd "$WORK" || exit 1
fail() { echo "FAIL: $*" >&2; exit 1; }

"$CLI" phantom head --size 64,64,40 --spacing 2,2,3 -o head.nrrd >/dev/null || fail "phantom"
# Everything within 12 mm of the centre: a ball, named as the recovered study must show it.
"$CLI" segment head.nrrd --seed 0,0,0 --lower -5000 --upper 5000 --max-distance 12 \
  --name crash_edit -o edit.seg.nrrd >/dev/null || fail "segment"

export VIREN_RECOVERY_DIR=$WORK/recovery VIREN_AUTOSAVE_SECONDS=1
"$VIREN" head.nrrd --no-settings --labelmap edit.seg.nrrd >first.log 2>&1 &
pid=$!
# The record names the process once its first recovery file is written.
for _ in $(seq 1 300); do
  if ls recovery/*.json >/dev/null 2>&1; then break; fi
  kill -0 $pid 2>/dev/null || fail "viren ended before it autosaved: $(cat first.log)"
  sleep 0.2
done
ls recovery/*.json >/dev/null 2>&1 || { kill -9 $pid; fail "no recovery written within 60 s"; }
grep -q "\"pid\": $pid" recovery/*.json || fail "the record does not name the process $pid"
sleep 0.5
kill -9 $pid
wait $pid 2>/dev/null
recovered=$(ls recovery/*.viren) || fail "no recovery session beside the record"
echo "killed $pid; left: $(ls recovery | tr '\n' ' ')"

"$VIREN" --no-settings --recover --screenshot shot.png >second.log 2>&1 || fail "recovering run: $(cat second.log)"
cat second.log
grep -q "recovered the unsaved work of" second.log || fail "nothing recovered"
grep -q "Synthetic head phantom (volume)" second.log || fail "the volume was not recovered"
grep -q "edit.seg.nrrd (labelmap)" second.log || fail "the label map (the edit) was not recovered"
[ -s shot.png ] || fail "no screenshot"
# The recovering run ended cleanly: the old recovery and record are gone, and none of its own.
[ ! -e "$recovered" ] || fail "the recovered file is still there"
! ls recovery/*.json >/dev/null 2>&1 || fail "records left: $(ls recovery)"
echo "PASS"
