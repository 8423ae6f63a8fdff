#!/usr/bin/env bash
# The command line as an attacker and a careless user would use it: names are labels, never
# paths; outputs go only under the folder asked for; castaway replaces or removes only what it
# wrote; a failed write leaves the previous results; every exit status is the documented one.
# Usage: cli_hardening.sh CASTAWAY SOURCE_DIR WORK_DIR CASE
set -u
CLI=$1 SRC=$2 WORK=$3 CASE=$4
rm -rf "$WORK" "$WORK.log" && mkdir -p "$WORK" "$WORK.log" && cd "$WORK" || exit 1
LOG=$WORK.log  # the output of the commands run, outside the folders they may write
# OpenMPI's singleton start-up keeps its data in shared-memory files; with a file-size limit it
# needs the plain datastore (no effect on a build without MPI).
export PMIX_MCA_gds=hash

fail() { echo "FAIL ($CASE): $*" >&2; exit 1; }
# run EXPECTED_STATUS COMMAND...: runs it, keeps stdout in $out and stderr in $err.
run() {
  local expected=$1; shift
  "$@" >"$LOG/stdout" 2>"$LOG/stderr"; status=$?
  out=$(cat "$LOG/stdout"); err=$(cat "$LOG/stderr")
  [ "$status" = "$expected" ] || fail "expected exit $expected, got $status from: $* ; stderr: $err"
}
says() { grep -qF -- "$1" <<<"$err" || fail "message lacks '$1': $err"; }
# A listing of everything under a folder, links not followed, with file contents hashed.
snapshot() { (cd "$1" && find . -printf '%p %y %l\n' | sort && find . -type f -print0 | sort -z | xargs -0 -r sha256sum); }

# A fast search: 20 one-second scans on a 40 x 40 grid.
scenario() {  # scenario FILE NAME-AS-YAML [EXTRA YAML]
  cat >"$1" <<EOF
name: $2
grid: {center: [0, 0], width: 2000, height: 2000, cell_size: 50}
prior: {mean: [0, 0], sigma: 300}
vehicle: {start: {x: -600, y: -600, heading_deg: 0}}
mission: {duration: 20, report_times: [10, 20], snapshot_times: [20]}
${3:-}
EOF
}

case "$CASE" in
names_are_labels)
  # A name that looks like a path, or is absolute, writes under out/ as one plain folder name.
  mkdir parent && cd parent
  scenario up.yaml '"../escape"'
  scenario abs.yaml "\"$WORK/absolute\""
  scenario dots.yaml '".."'
  run 0 "$CLI" run up.yaml --quiet
  [ -f "out/_._escape/summary.json" ] || fail "no out/_._escape/summary.json: $(find . | sort)"
  run 0 "$CLI" evaluate abs.yaml dots.yaml --trials 50 --quiet
  run 0 "$CLI" compare abs.yaml --planners greedy --trials 50 --quiet
  [ "$(ls "$WORK")" = "parent" ] || fail "something was written outside the folder asked for: $(ls "$WORK")"
  # --force with name ".." replaces out/_. only, never the current folder.
  touch keep.txt
  run 0 "$CLI" run dots.yaml --quiet --force
  run 0 "$CLI" run dots.yaml --quiet --force
  [ -f keep.txt ] && [ -f up.yaml ] || fail "--force with name '..' removed files of the current folder"
  ;;
bad_names)
  for name in '""' '"a\0b"' '"\e[2J\e[31mred"' "\"$(printf 'x%.0s' {1..300})\"" '"a\nb"' '"right\u202eleft"'; do
    scenario bad.yaml "$name"
    run 2 "$CLI" run bad.yaml --out out
    says "bad.yaml:1: name:"
    [ ! -e out ] || fail "a refused scenario wrote outputs"
    grep -q $'\x1b' <<<"$err" && fail "raw escape codes reached the terminal"
  done
  # Text that is not UTF-8 is refused before the run, at its line.
  printf 'name: caf\xe9\n' >latin1.yaml
  run 2 "$CLI" run latin1.yaml --out out
  says "latin1.yaml:1:"
  says "UTF-8"
  printf 'name: ok\ndescription: "\xff"\n' >latin1.yaml
  run 2 "$CLI" run latin1.yaml --out out
  says "latin1.yaml:2:"
  ;;
force_replaces_only_castaway_folders)
  scenario s.yaml ok
  mkfifo fifo
  mkdir mine && echo precious >mine/summary.json
  before=$(snapshot .)
  for target in . fifo mine /dev/null; do
    run 2 "$CLI" run s.yaml --out "$target" --force --quiet
  done
  [ "$(snapshot .)" = "$before" ] || fail "a refused --force changed something"
  [ -p fifo ] || fail "the FIFO is gone"
  # The current folder, when empty, simply works.
  mkdir empty && cd empty
  run 0 "$CLI" run ../s.yaml --out . --quiet
  [ -f summary.json ] && [ -f .castaway ] || fail "--out . in an empty folder wrote nothing"
  run 2 "$CLI" run ../s.yaml --out . --quiet
  says "--force"
  run 0 "$CLI" run ../s.yaml --out . --quiet --force
  ;;
planted_links_are_not_followed)
  scenario s.yaml ok
  echo untouched >victim
  run 0 "$CLI" run s.yaml --out out --quiet
  rm out/summary.json && ln -s "$WORK/victim" out/summary.json
  rm out/trajectory.csv && ln -s "$WORK/victim" out/trajectory.csv
  run 0 "$CLI" run s.yaml --out out --quiet --force
  [ "$(cat victim)" = untouched ] || fail "the planted link was followed"
  [ ! -L out/summary.json ] || fail "the planted link is still there"
  # The output folder itself a link: refused.
  mkdir real && ln -s real linked
  run 2 "$CLI" run s.yaml --out linked --quiet
  says "symbolic link"
  ;;
one_writer_at_a_time)
  # The first run holds the folder for as long as it runs; a second is refused, whole.
  # The six-hour raft searched for two days: long enough (tens of seconds) to be interrupted.
  sed 's/^  duration: 21600 .*/  duration: 172800/' "$SRC/examples/raft-6h-soak.yaml" >raft-6h-soak.yaml
  grep -q '^  duration: 172800' raft-6h-soak.yaml || fail "the soak example's duration line changed"
  "$CLI" run raft-6h-soak.yaml --out out --quiet &
  first=$!
  for _ in $(seq 100); do ls -a out 2>/dev/null | grep -q castaway-staging && break; sleep 0.1; done
  run 2 "$CLI" run "$SRC/examples/paper-static-greedy.yaml" --out out --quiet --force
  says "another castaway run is writing to this folder"
  kill -INT $first; wait $first; status=$?
  [ "$status" = 130 ] || fail "the first run ended with $status, not 130"
  grep -q '"name": "raft-6h-soak"' out/summary.json || fail "the first run's results are not whole in place"
  # Two scenarios of one name in one command: refused before anything flies.
  scenario a.yaml same && scenario b.yaml same
  run 2 "$CLI" compare a.yaml b.yaml --planners greedy --trials 50 --out cmp --quiet
  says "would write to the same folder"
  run 2 "$CLI" run a.yaml b.yaml --out several --quiet
  [ ! -e cmp ] && [ ! -e several ] || fail "a refused command wrote outputs"
  ;;
failed_writes_keep_the_previous_results)
  scenario s.yaml ok
  run 0 "$CLI" evaluate s.yaml --trials 200 --out eval --quiet
  before=$(snapshot eval)
  # A file-size limit makes the disk "full": every write fails with EFBIG.
  run 1 bash -c "trap '' XFSZ; ulimit -f 16; exec \"$CLI\" evaluate s.yaml --trials 200 --out eval --quiet --force"
  says "eval/ok/evaluation"
  says "File too large"
  [ "$(snapshot eval)" = "$before" ] || fail "the failed write changed the previous results"
  run 1 bash -c "\"$CLI\" scenario >/dev/full"
  says "standard output: write failed"
  ;;
tables_escape_names)
  scenario s.yaml "'a|b, \"c\"'"
  run 0 "$CLI" compare s.yaml --planners greedy,random_walk --trials 100 --out cmp --quiet
  /usr/bin/python3 - cmp/compare.csv <<'EOF' || fail "compare.csv does not read back"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1], newline='')))
assert rows and all(r['scenario'] == 'a|b, "c"' for r in rows), rows
assert {r['planner'] for r in rows} == {'greedy', 'random_walk'}, rows
EOF
  grep -qF '| a\|b, "c" | greedy |' cmp/compare.md || fail "compare.md does not escape '|': $(cat cmp/compare.md)"
  ;;
command_line_errors_exit_2)
  scenario s.yaml ok
  run 2 "$CLI"
  run 2 "$CLI" fly
  run 2 "$CLI" run s.yaml --no-such-option
  run 2 "$CLI" evaluate s.yaml --trials 0
  run 2 "$CLI" evaluate s.yaml --trials 1e9
  run 2 "$CLI" evaluate s.yaml --threads 2147483647
  run 2 "$CLI" evaluate s.yaml --seed 18446744073709551616
  says "--seed"
  run 2 "$CLI" evaluate s.yaml --seed -1
  run 2 "$CLI" compare s.yaml --random 1e9
  run 2 "$CLI" compare s.yaml --random 1000000000
  run 0 "$CLI" --help
  run 0 "$CLI" evaluate s.yaml --seed 18446744073709551615 --trials 20 --out e --quiet
  grep -q '"seed": 18446744073709551615' e/ok/evaluation.json || fail "the seed was not kept whole"
  [ "$(ls)" = "e
s.yaml" ] || fail "a refused command line wrote something: $(ls)"
  ;;
refused_scenarios_exit_2)
  # Each refused before anything flies or is written, naming the file and the key.
  check() {  # check FILE KEY
    run 2 "$CLI" run "$1" --out out --quiet
    says "$1:"
    says "$2"
    [ ! -e out ] || fail "a refused scenario wrote outputs"
  }
  scenario t.yaml ok "" && sed -i 's/report_times: \[10, 20\]/report_times: [10.2, 10.7, 20]/' t.yaml
  check t.yaml "mission.report_times[1]: falls on the same scan as 10.2 s"
  scenario t.yaml ok "" && sed -i 's/snapshot_times: \[20\]/snapshot_times: [0.5]/' t.yaml
  check t.yaml "mission.snapshot_times[0]"
  printf '%%YAML 1.2\n---\nname: directive\n' >directive.yaml
  run 0 "$CLI" run directive.yaml --out directive --quiet
  printf 'name: !!binary aGVsbG8=\n' >tag.yaml
  check tag.yaml "name: has the YAML tag !!binary"
  printf 'name: x\nsensor: !radar {}\n' >tag.yaml
  check tag.yaml "sensor: has the YAML tag !radar"
  printf 'prior:\n  type: polygon\n  vertices: [[0, 0], [100, 100], [100, 0], [0, 100]]\n' >bowtie.yaml
  check bowtie.yaml "prior.vertices: must be a simple polygon: edge 0 (vertices 0 to 1) meets edge 2"
  scenario sweeps.yaml ok "sensor: {type: disc, radius: 0, edge_width: 0.001}
planner: {type: pattern, pattern: parallel_track}"
  check sweeps.yaml "planner.track_spacing"
  run 2 "$CLI" run /dev/zero --out out
  says "larger than 1 MiB"
  scenario long.yaml ok "" && sed -i 's/mission: .*/mission: {duration: 9000000, dt: 3}/; s/cell_size: 50/cell_size: 2/' long.yaml
  check long.yaml "mission.duration: this search would take about"
  says "--allow-long-run"
  ;;
allow_long_run_goes_ahead)
  scenario long.yaml ok "" && sed -i 's/mission: .*/mission: {duration: 9000000, dt: 3}/; s/cell_size: 50/cell_size: 2/' long.yaml
  "$CLI" run long.yaml --out out --allow-long-run 2>"$LOG/progress" >/dev/null &
  pid=$!
  # The first scan is announced, however long the search.
  for _ in $(seq 600); do grep -q "scan 1/3000000" "$LOG/progress" && break; kill -0 $pid 2>/dev/null || break; sleep 0.1; done
  grep -q "scan 1/3000000" "$LOG/progress" || fail "no progress line at the first scan: $(cat "$LOG/progress")"
  kill -INT $pid; wait $pid; status=$?
  [ "$status" = 130 ] || fail "--allow-long-run did not start the search (exit $status): $(cat "$LOG/progress")"
  /usr/bin/python3 -c "
import json; s = json.load(open('out/summary.json'))
assert s['interrupted'] and s['result']['cumulative_pod_at']['9000000'] is None, s['result']
" || fail "an interrupted run reported P for a time it never reached"
  ;;
memory_limits_of_the_process)
  # ulimit -v is this process's memory: a grid beyond it is refused with the estimate, not flown.
  scenario big.yaml ok "" && sed -i 's/cell_size: 50/cell_size: 0.5/' big.yaml
  run 2 bash -c "ulimit -v 1000000; exec \"$CLI\" run big.yaml --out out --quiet"
  says "big.yaml:2: grid: this search needs about"
  says "ulimit -v"
  [ ! -e out ] || fail "a refused scenario wrote outputs"
  ;;
mpirun_without_mpi)
  scenario s.yaml ok
  run 2 env OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=0 "$CLI" run s.yaml --out out --quiet
  says "built without MPI"
  [ ! -e out ] || fail "wrote outputs under a refused mpirun"
  ;;
mpi_failure_on_one_rank_ends_all)
  # $5: mpirun. Rank 1 is given a file that does not exist: every rank ends, with the message.
  scenario s.yaml ok
  run 2 timeout 60 "$5" --oversubscribe -np 1 "$CLI" evaluate s.yaml --trials 100 --out out --quiet : \
    -np 1 "$CLI" evaluate missing.yaml --trials 100 --out out --quiet
  says "missing.yaml: cannot read file"
  run 2 timeout 60 "$5" --oversubscribe -np 1 "$CLI" evaluate s.yaml --trials 100 --out out --quiet : \
    -np 1 "$CLI" evaluate s.yaml --trials 101 --out out --quiet
  says "different commands or scenarios"
  ;;
sigint_stops_within_a_second)
  # SIGINT while flying: castaway stops within a second, exits 130 and leaves a readable partial
  # result marked as such; P is reported only for the times it reached.
  "$CLI" run "$SRC/examples/raft-6h-soak.yaml" --out out 2>"$LOG/progress" >/dev/null &
  pid=$!
  for _ in $(seq 200); do grep -q "scan " "$LOG/progress" && break; sleep 0.05; done
  grep -q "scan " "$LOG/progress" || fail "the search never started: $(cat "$LOG/progress")"
  kill -INT $pid
  start=$(date +%s%N)
  for _ in $(seq 100); do kill -0 $pid 2>/dev/null || break; sleep 0.02; done
  elapsed=$(( ($(date +%s%N) - start) / 1000000 ))
  kill -0 $pid 2>/dev/null && { kill -9 $pid; fail "still running 2 s after SIGINT"; }
  wait $pid; status=$?
  [ "$status" = 130 ] || fail "exit $status after SIGINT, not 130"
  [ "$elapsed" -lt 1000 ] || fail "took $elapsed ms to stop"
  /usr/bin/python3 -c "
import json; s = json.load(open('out/summary.json'))
assert s['interrupted'] is True and 1 <= s['completed_steps'] < 21600, s['completed_steps']
assert s['result']['cumulative_pod_at']['21600'] is None, s['result']['cumulative_pod_at']
" || fail "summary.json is not a marked partial result"
  for f in trajectory.csv detection.png; do [ -f "out/$f" ] || fail "partial result lacks $f"; done
  ;;
*)
  fail "no such case"
  ;;
esac
echo "ok ($CASE)"
