#!/usr/bin/env bash
# The installed package as a C++ user meets it: `cmake --install` into a temporary prefix,
# then examples/consumer (a program calling run_scenario()) configured and built out of tree
# against that prefix only (find_package(hopslope CONFIG), hopslope::run and
# hopslope::scenarios, no C++ standard set by the consumer: the exported targets carry
# cxx_std_20; no engine SDK header on its include path). It runs the paper's compensator on
# slope30 on core and on a rigid engine (ODE where it is built), and its status, drifts and hop count must equal, at full
# precision (%.17g of both), what the installed `hopslope run --json` prints for the same
# inputs, and so must the installed compare's. A sweep spec installed under share/hopslope/sweeps
# runs from there through the installed cluster/sweep.sbatch (the same bytes as in the tree).
# Usage: install_consumer_test.sh BUILD_DIR SOURCE_DIR CXX_COMPILER BUILD_TYPE "CXX_FLAGS"
set -u
. "$(dirname "$0")/sdk_harness.sh"  # $build $src $cxx $type $flags, $prefix installed
for f in include/hopslope/runner.hpp include/hopslope/batch.hpp include/hopslope/metrics.hpp \
         include/hopslope/health.hpp include/hopslope/sensing.hpp include/hopslope/scenario_io.hpp \
         lib/libhopslope_run.a lib/libhopslope_engine_api.a lib/libhopslope_scenarios.a \
         lib/libhopslope_engine_core.a lib/cmake/hopslope/hopslopeTargets.cmake \
         share/hopslope/cluster/submit_sweep.sh share/hopslope/cluster/sweep.sbatch; do
  check "installed $f" test -e "$prefix/$f"
done
check "the cluster scripts are executable" test -x "$prefix/share/hopslope/cluster/submit_sweep.sh" -a \
  -x "$prefix/share/hopslope/cluster/sweep.sbatch"
n_src=$(ls "$src"/sweeps/*.json | wc -l)
n_inst=$(ls "$prefix"/share/hopslope/sweeps/*.json 2> /dev/null | wc -l)
check "every sweep spec installed ($n_inst of $n_src)" test "$n_src" -gt 0 -a "$n_inst" -eq "$n_src"

# Out of tree: a copy of the example folder, nothing of the source or build tree on any path.
cp -r "$src/examples/consumer" "$tmp/consumer-src"
cmake -S "$tmp/consumer-src" -B "$tmp/consumer-build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE="$type" -DCMAKE_CXX_FLAGS="$flags" > "$tmp/configure.log" 2>&1
check "the consumer configures against the installed package" test $? -eq 0 || cat "$tmp/configure.log"
cmake --build "$tmp/consumer-build" > "$tmp/build.log" 2>&1
check "the consumer builds" test $? -eq 0 || cat "$tmp/build.log"
ninja="$tmp/consumer-build/build.ninja"
check "its build used nothing of the source or build tree" bash -c "! grep -qF -e '$src/' -e '$build/' '$ninja'"
check "it is compiled as C++20 (cxx_std_20 from the exported targets)" grep -Eq -- '-std=(c|gnu)\+\+(20|2a)' "$ninja"
# Include paths: the prefix's and Eigen's (the public headers' vector types), no engine SDK's.
incs=$(sed -n 's/^ *INCLUDES = //p' "$ninja" | tr ' ' '\n' | grep -v -e '^-isystem$' -e '^-I$' -e '^$' | sed 's/^-I//;s/^-isystem//' | sort -u)
bad=$(printf '%s\n' "$incs" | grep -v -x -F "$prefix/include" | grep -v eigen3)
check "no include path but the prefix's and Eigen's (got: $(echo $incs))" test -n "$incs" -a -z "$bad"

consumer="$tmp/consumer-build/hopslope_consumer"
hopslope="$prefix/bin/hopslope"
# The rigid engine: ODE, else Bullet, else MuJoCo, whichever this build has.
built=$("$hopslope" engines | awk '{print $1}')
rigid=""
for e in ode bullet mujoco; do
  if printf '%s\n' "$built" | grep -qx "$e"; then rigid=$e; break; fi
done
check "a rigid engine is built (got '$rigid')" test -n "$rigid"
check "installed lib/libhopslope_engine_$rigid.a" test -e "$prefix/lib/libhopslope_engine_$rigid.a"
for engine in core $rigid; do
  sets=(control=both duration_s=1)
  "$consumer" slope30 "$engine" "${sets[@]}" > "$tmp/lib_$engine.txt" 2> "$tmp/lib_$engine.err"
  check "consumer: run_scenario(slope30, $engine) exits 0" test $? -eq 0 || cat "$tmp/lib_$engine.err"
  "$hopslope" run --scenario slope30 --engine "$engine" --control both --set duration_s=1 --json \
    > "$tmp/cli_$engine.json" 2> "$tmp/cli_$engine.err"
  check "installed hopslope run --json on $engine exits 0" test $? -eq 0 || cat "$tmp/cli_$engine.err"
  "$py" - "$tmp/cli_$engine.json" > "$tmp/cli_$engine.txt" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print("engine %s\nstatus %s" % (j["engine"], j["status"]))
print("drift_m %.17g\ncom_drift_m %.17g" % (j["drift_m"], j["com_drift_m"]))
print("hops %d" % j["hops"])
PY
  check "the CLI's $engine run is the compensator's (control both) with a hop" \
    "$py" -c "import json,sys; j=json.load(open(sys.argv[1])); sys.exit(0 if j['control']=='both' and j['hops']>=1 and j['drift_m']!=0 else 1)" "$tmp/cli_$engine.json"
  check "consumer = hopslope run --json on $engine (status, drifts at %.17g, hops)" \
    diff "$tmp/cli_$engine.txt" "$tmp/lib_$engine.txt"
  echo "install_consumer: $engine: $(tr '\n' ' ' < "$tmp/lib_$engine.txt")"
done

# The installed binary's compare: its rigid run with the compensator (both) is the consumer's.
"$hopslope" compare --engines "$rigid" --tilts 0 --set duration_s=1 --json --jobs 2 > "$tmp/cmp.json" 2> "$tmp/cmp.err"
check "installed hopslope compare --json exits 0" test $? -eq 0 || cat "$tmp/cmp.err"
"$py" - "$tmp/cmp.json" "$rigid" > "$tmp/cmp_rigid.txt" <<'PY'
import json, sys
j = [r for r in json.load(open(sys.argv[1])) if r["engine"] == sys.argv[2] and r["label"] == "both"]
for r in j:
    print("engine %s\nstatus %s" % (r["engine"], r["status"]))
    print("drift_m %.17g\ncom_drift_m %.17g" % (r["drift_m"], r["com_drift_m"]))
    print("hops %d" % r["hops"])
PY
check "compare's $rigid run with both = the consumer's (status, drifts at %.17g, hops)" diff "$tmp/cmp_rigid.txt" "$tmp/lib_$rigid.txt"

# A sweep spec from the installed share/hopslope/sweeps, run as a Slurm array task would run
# it (the installed cluster/sweep.sbatch, task 1 of 700, $HOPSLOPE = the installed binary,
# one core): two core cases of mc_pos_noise (1400 in the plan), the same bytes as the build
# tree's binary on the source tree's spec.
spec=mc_pos_noise.json
(unset SLURM_CPUS_PER_TASK; SLURM_ARRAY_TASK_ID=1 HOPSLOPE="$hopslope" \
  "$prefix/share/hopslope/cluster/sweep.sbatch" run "$prefix/share/hopslope/sweeps/$spec" "$tmp/sweep_inst" 700) \
  > "$tmp/sweep_inst.log" 2>&1
check "installed sweep.sbatch run (task 1/700) exits 0" test $? -eq 0 || cat "$tmp/sweep_inst.log"
"$build/tools/hopslope" sweep "$src/sweeps/$spec" --shard 1/700 --jobs 1 --no-plots --out "$tmp/sweep_tree/shard-1" \
  > "$tmp/sweep_tree.log" 2>&1
check "the build tree's sweep of the same shard exits 0" test $? -eq 0 || cat "$tmp/sweep_tree.log"
check "the installed sweep wrote its 2 records" test "$(wc -l < "$tmp/sweep_inst/shard-1/records-1-of-700.jsonl")" -eq 2
for f in sweep.json records-1-of-700.jsonl; do
  check "installed sweep: $f = the build tree's" cmp "$tmp/sweep_inst/shard-1/$f" "$tmp/sweep_tree/shard-1/$f"
done

# A bad engine reaches the consumer as the library's one-line ParamError.
"$consumer" slope30 no_such_engine > /dev/null 2> "$tmp/bad.err"
check "consumer: an unknown engine is the library's error (exit 2)" test $? -eq 2
check "... naming the engine" grep -q "no_such_engine" "$tmp/bad.err"

echo "install_consumer: $pass passed, $fail failed"
test "$fail" -eq 0
