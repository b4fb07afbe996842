#!/usr/bin/env bash
# The OpenCL backend on a lent NVIDIA GPU machine (see /work/shared/GPU.md):
# what is there, the device, the OpenCL tests, the throughput bench, a
# reachability map, giving up early (--stall), single solves through evoik
# serve, a table.
# Prepare HERE first with bench/gpu-prepare.sh (a Release build/, its programs
# copied into .gpu-build/, and .gpu-libs/), carry [".gpu-build", ".gpu-libs"],
# then run on the GPU machine from the repository root:
#   bash bench/gpu-check.sh        (about 5 minutes at most)
# Environment: GPU_CHECK_BATCH (default 200000) problems in the bench batch;
# GPU_CHECK_STALL_TARGETS (default 20000) targets of the stall section.
# Order: what the figures need first (machine, driver, devices, registers,
# throughput), then the OpenCL tests, then the rest in what time is left. The
# whole output goes to $OUT/gpu-check.log as well (the device tool returns
# only its tail), and the logs of each section into $OUT/gpu-check/.
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ROOT=$PWD
LIBS=$ROOT/.gpu-libs
BATCH=${GPU_CHECK_BATCH:-200000}
START=$(date +%s)
TMP=$(mktemp -d /tmp/evoik-gpu-check.XXXXXX)
KEEP=${OUT:-$(mktemp -d /tmp/evoik-gpu-check-logs.XXXXXX)}  # (kept: $TMP is removed at the end)
mkdir -p "$KEEP"
# (tee deaf to the signals a timeout sends the whole group: it died with bash, and the summary on EXIT reached nothing)
exec > >(trap '' INT TERM HUP; exec tee "$KEEP/gpu-check.log") 2>&1
TEE=$!
export EVOIK_CACHE_DIR=$TMP/cache
# NVIDIA's driver caches built programs itself and then returns an empty
# build log: -cl-nv-verbose's register counts would be lost on a second try.
# Only the commands that read those logs set CUDA_CACHE_DISABLE=1: for the
# whole script it made every test and CLI process pay the JIT again.
declare -A RESULT
# sources the carried binaries were built from (bench/gpu-prepare.sh writes
# the same sum into .gpu-build/SOURCES)
sources_sum() {
  find kernels host bench tests CMakeLists.txt -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.cl' \
    -o -name '*.inc' -o -name '*.in' -o -name '*.txt' -o -name '*.cmake' -o -name '*.yaml' \) -print0 2>/dev/null |
    LC_ALL=C sort -z | xargs -0 sha256sum | sha256sum | cut -c1-16
}

SECTION=
section() { SECTION=$*; echo; echo "== $* ($(( $(date +%s) - START )) s)"; }
STATUS=0  # the exit status: 1 once a test fails or a program exits otherwise than expected
FAILURES=  # which (the summary's line: an exit 1 said nothing of where)
# failed_if RC [HIGHEST_EXPECTED [WHICH]]: a timeout (124, or 137 after -k) too, as the programs read what they are given
# and end (a hang); a test pass cut short by its time is the one exception, said in the summary, and checked apart
failed_if() {
  [ "$1" -le "${2:-0}" ] && return
  STATUS=1
  FAILURES="${FAILURES:+$FAILURES; }${SECTION%% (*}${3:+ $3}: exit $1$( [ "$1" -eq 124 ] || [ "$1" -eq 137 ] && echo ' (its time ran out)')"
}

# The summary and the logs, on EXIT: also where a step ends the script early (exit 2 below), with what ran.
finish() {
  section "summary"
  printf '%-10s %s\n' "GPU" "${RESULT[gpu]}" "driver" "${RESULT[driver]}" "device" "${RESULT[device]}" "devices" "${RESULT[devices]}" \
    "sources" "${RESULT[sources]}" \
    "tests" "${RESULT[tests]}" "threads" "${RESULT[threads]:-not run}" "opencl" "${RESULT[opencl]:-not run}" "" "${RESULT[opencl_time]:-}" \
    "" "${RESULT[opencl_device]:-}" \
    "reach" "opencl ${RESULT[reach_opencl]:-not run}; threads ${RESULT[reach_threads]:-not run}" \
    "serve" "opencl ${RESULT[serve_opencl]:-not run}; threads ${RESULT[serve_threads]:-not run}" \
    "stall" "${RESULT[stall]:-not run}" \
    "m24" "${RESULT[m24]:-not run}" "maxrreg128" "${RESULT[maxrreg128]:-not run}" "inline" "${RESULT[inline]:-not run}" "unroll" "${RESULT[unroll]:-not run}" \
    "regs" "puma560 float: ${RESULT[res_puma560_float]:-?}; double: ${RESULT[res_puma560_double]:-?}; pa10-7c float: ${RESULT[res_pa10-7c_float]:-?}" \
    "batch" "$BATCH (puma560, evoik, float, 1 mm / 0.5 deg, m = 16 but m24; threads and opencl: --precision float --repeat 3)" "time" "$(( $(date +%s) - START )) s" \
    "failures" "${FAILURES:-none}"
  mkdir -p "$KEEP/gpu-check"
  cp "$TMP"/*.log "$TMP"/*.json "$TMP"/*.jsonl "$TMP"/*.md "$TMP"/*.err "$KEEP/gpu-check/" 2>/dev/null
  echo "logs: $KEEP/gpu-check.log and $KEEP/gpu-check/"
  rm -rf "$TMP"
  # the log whole before the script ends: close the pipe to tee and wait for it
  exec >&- 2>&-
  wait "$TEE" 2>/dev/null
}
trap finish EXIT

section "machine"
uname -srm
# (each call that talks to the driver under a timeout: a driver that hangs at its start lost the whole run)
timeout -k 5 30 nvidia-smi -L 2>&1 || echo "nvidia-smi: not available (or hung)"
timeout -k 5 30 nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader 2>/dev/null
GPU=$(timeout -k 5 30 nvidia-smi --query-gpu=name --format=csv,noheader 2>/dev/null | head -1)
RESULT[gpu]=${GPU:-none found}
echo "glibc: $(ldd --version 2>/dev/null | head -1)"

section "NVIDIA OpenCL driver"
NV_OCL=$(ldconfig -p 2>/dev/null | awk '/libnvidia-opencl\.so\.1 .*x86-64/ {print $NF; exit}')
echo "ldconfig: ${NV_OCL:-no libnvidia-opencl.so.1}"
echo "find / -name 'libnvidia-opencl*':"
FOUND=$(timeout -k 5 30 find /usr /lib /lib64 /lib32 /opt /etc /run /usr/local \( -path "$ROOT" \) -prune -o -name 'libnvidia-opencl*' -print 2>/dev/null | sort -u)
echo "${FOUND:-  (none)}"
[ -z "$NV_OCL" ] && NV_OCL=$(echo "$FOUND" | grep -v -e i386 -e lib32 | grep 'libnvidia-opencl\.so\.1$' | head -1)
[ -z "$NV_OCL" ] && NV_OCL=$(echo "$FOUND" | grep -v -e i386 -e lib32 | grep 'libnvidia-opencl\.so' | head -1)
RESULT[driver]=${NV_OCL:-no libnvidia-opencl.so found}
# the OpenCL driver needs CUDA's driver library and the PTX JIT too, and the device nodes
echo "libcuda, PTX JIT, NVVM and the compiler (what NVIDIA's OpenCL loads; without the last two devices list but builds fail):"
timeout -k 5 30 find /usr /lib /lib64 /opt /usr/local \( -path "$ROOT" \) -prune -o \( -name 'libcuda.so*' -o -name 'libnvidia-ptxjitcompiler.so*' \
  -o -name 'libnvidia-compiler*.so*' -o -name 'libnvidia-nvvm.so*' \) \
  -print 2>/dev/null | sort -u | sed 's/^/  /'
echo "device nodes: $(ls /dev/nvidia* 2>/dev/null | tr '\n' ' ')"
echo "ls /etc/OpenCL/vendors:"
ls -l /etc/OpenCL/vendors 2>&1
for f in /etc/OpenCL/vendors/*.icd; do [ -f "$f" ] && echo "  $f: $(cat "$f")"; done

# The ICD loader finds drivers through .icd files: write one for NVIDIA where
# the image has none.
if ! grep -qs nvidia /etc/OpenCL/vendors/*.icd; then
  if [ -n "$NV_OCL" ]; then
    mkdir -p "$TMP/vendors"
    echo "$NV_OCL" > "$TMP/vendors/nvidia.icd"
    export OCL_ICD_VENDORS=$TMP/vendors
    echo "wrote $TMP/vendors/nvidia.icd -> $NV_OCL; OCL_ICD_VENDORS=$OCL_ICD_VENDORS"
    RESULT[driver]="$NV_OCL (our .icd)"
  else
    echo "FINDING: no NVIDIA OpenCL driver (libnvidia-opencl.so*) on this machine"
  fi
fi

section "libraries"
# The carried programs (.gpu-build/, laid out as build/) where no build/ came
# along: the tests find the CLI under build/host.
if [ ! -e build/host/evoik ] && [ -x .gpu-build/host/evoik ]; then
  rm -rf build && ln -s .gpu-build build && echo "linked build -> .gpu-build"
fi
if [ ! -d "$LIBS" ] || [ ! -x build/host/evoik ]; then
  echo "missing .gpu-build/ (or build/) or .gpu-libs/: run bench/gpu-prepare.sh on the build machine and carry both" >&2
  exit 2
fi
# Our libraries without the carried libc (mixing a libc with another ld.so
# breaks); the carried libstdc++ only where the image's is older than GCC 12's.
mkdir -p "$TMP/lib"
for f in "$LIBS"/usr/lib/x86_64-linux-gnu/*.so* "$LIBS"/lib/x86_64-linux-gnu/libgcc_s.so.1; do
  case $(basename "$f") in libstdc++*) continue ;; esac
  ln -sf "$f" "$TMP/lib/"
done
SYS_CXX=$(ldconfig -p 2>/dev/null | awk '/libstdc\+\+\.so\.6 .*x86-64/ {print $NF; exit}')
if [ -z "$SYS_CXX" ] || ! grep -qa GLIBCXX_3.4.30 "$SYS_CXX"; then
  ln -sf "$LIBS"/usr/lib/x86_64-linux-gnu/libstdc++.so.6 "$TMP/lib/"
  echo "using the carried libstdc++ (image: ${SYS_CXX:-none})"
fi
export LD_LIBRARY_PATH=$TMP/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
# The binaries need glibc >= 2.35; on an older image run them with the carried
# loader and libc.
RUN=()
if ! build/host/evoik --version >/dev/null 2>&1; then
  LOADER=$(ls "$LIBS"/lib64/ld-linux-x86-64.so.2 "$LIBS"/lib/x86_64-linux-gnu/ld-linux-x86-64.so.2 2>/dev/null | head -1)
  RUN=("$LOADER" --library-path "$TMP/lib:$LIBS/lib/x86_64-linux-gnu:$LIBS/usr/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}")
  echo "the image's glibc is too old: running through $LOADER (CLI tests that start evoik themselves will fail)"
fi
"${RUN[@]}" build/host/evoik --version || { echo "evoik does not start" >&2; exit 2; }
# binaries built from other sources than this checkout's would measure other code
if [ -f build/SOURCES ]; then
  if [ "$(cat build/SOURCES)" = "$(sources_sum)" ]; then RESULT[sources]="the checkout's ($(cat build/SOURCES))"
  else RESULT[sources]="STALE: built from $(cat build/SOURCES), the checkout is $(sources_sum): rerun bench/gpu-prepare.sh"; fi
else
  RESULT[sources]="unknown (no build/SOURCES: bench/gpu-prepare.sh writes it)"
fi
echo "sources: ${RESULT[sources]}"
# The tests run the CLI and read the kernels at the paths they were built with.
BUILT_SRC=$(grep -ao '/[[:alnum:]_./-]*/build/host/evoik' build/tests/evoik_tests 2>/dev/null | head -1)
BUILT_SRC=${BUILT_SRC%/build/host/evoik}
BUILT_SRC=${BUILT_SRC:-/work/main}
if [ "$(readlink -f "$BUILT_SRC" 2>/dev/null)" != "$ROOT" ]; then
  if [ ! -e "$BUILT_SRC" ]; then
    mkdir -p "$(dirname "$BUILT_SRC")" && ln -s "$ROOT" "$BUILT_SRC" && echo "linked $BUILT_SRC -> $ROOT (the tests' build paths)"
  else
    echo "note: $BUILT_SRC exists and is not this checkout; the CLI tests may run another evoik"
  fi
fi

section "devices"
[ -x "$LIBS/usr/bin/clinfo" ] && timeout -k 5 30 "${RUN[@]}" "$LIBS/usr/bin/clinfo" -l 2>&1
timeout -k 5 30 "${RUN[@]}" build/host/evoik devices
RC=$?
# the image's own nvidia.icd may name a library the loader cannot find
# (a bare name outside the loader's cache): then ours, with the full path
if ! timeout -k 5 30 "${RUN[@]}" build/host/evoik devices 2>/dev/null | grep -qi nvidia && [ -n "$NV_OCL" ] && [ -z "${OCL_ICD_VENDORS:-}" ]; then
  mkdir -p "$TMP/vendors"
  echo "$NV_OCL" > "$TMP/vendors/nvidia.icd"
  export OCL_ICD_VENDORS=$TMP/vendors
  echo "no NVIDIA device through the image's .icd files: trying $TMP/vendors/nvidia.icd -> $NV_OCL"
  RESULT[driver]="$NV_OCL (our .icd, the image's found no device)"
  timeout -k 5 30 "${RUN[@]}" build/host/evoik devices
  RC=$?
fi
RESULT[devices]="exit $RC"
failed_if "$RC"
DEVICE=$(timeout -k 5 30 "${RUN[@]}" build/host/evoik devices --json 2>/dev/null | grep -o '"name": "[^"]*"' | head -1 | cut -d'"' -f4)
RESULT[device]=${DEVICE:-none}
# NVIDIA's build option for ptxas's resource report (other drivers reject it)
NV_VERBOSE=
timeout -k 5 30 "${RUN[@]}" build/host/evoik devices 2>/dev/null | grep -qi nvidia && NV_VERBOSE=-cl-nv-verbose

section "kernel resources (the driver's compiler, -cl-nv-verbose)"
# ptxas's registers, stack and spills per configuration, from the build log
# of a small bench batch (at most 20 s each)
for cfg in "puma560 float" "puma560 double" "pa10-7c float"; do
  set -- $cfg
  [ -x build/bench/evoik-bench ] || { echo "no build/bench/evoik-bench: skipped"; break; }
  LOG=$(CUDA_CACHE_DISABLE=1 EVOIK_OPENCL_OPTIONS=$NV_VERBOSE EVOIK_OPENCL_BUILD_LOG=1 EVOIK_CACHE_DIR=$TMP/cache-verbose timeout -k 5 20 \
    "${RUN[@]}" build/bench/evoik-bench throughput --robot "$1" --backend opencl --precision "$2" --batch 16 --warmup 0 \
    --quiet 2>&1 >/dev/null)
  echo "$1 $2:"
  if echo "$LOG" | grep -qE 'registers|spill'; then
    echo "$LOG" | grep -iE 'registers|spill|stack|lmem' | sed 's/^/  /' | head -12
  else
    echo "$LOG" | head -4 | cut -c1-300 | sed 's/^/  (no ptxas lines) /'
  fi
  REGS=$(echo "$LOG" | grep -o 'Used [0-9]* registers' | sort -t' ' -k2 -n | tail -1)
  RESULT[res_$1_$2]=${REGS:-no ptxas lines in the build log}
done

section "throughput (batch $BATCH)"
ELAPSED=$(( $(date +%s) - START ))
LEFT=$(( 290 - ELAPSED ))
if [ "$LEFT" -lt 30 ]; then
  echo "skipped: $ELAPSED s used"
elif [ -x build/bench/evoik-bench ]; then
  # float on both (threads: its packs of 8 floats), so that the ratio is of one arithmetic; one process per backend
  # (its rows print at its end: a failure or a timeout of one lost both), OpenCL first, at most 35 and 25 s
  timeout -k 5 "$(( LEFT > 70 ? 35 : LEFT / 2 ))" "${RUN[@]}" build/bench/evoik-bench throughput --robot puma560 --backend opencl \
    --precision float --repeat 3 --batch "$BATCH" --quiet 2>&1 | tee "$TMP/bench.log"
  failed_if "${PIPESTATUS[0]}" 0 opencl
  RESULT[opencl]=$(grep -o 'opencl: [0-9]* solves/s' "$TMP/bench.log" | head -1)
  RESULT[opencl_time]=$(grep -A1 'opencl: [0-9]* solves/s' "$TMP/bench.log" | grep -o 'time: .*' | head -1)
  RESULT[opencl_device]=$(grep -o 'opencl ([^)]*)' "$TMP/bench.log" | head -1)
  LEFT=$(( 290 - ( $(date +%s) - START ) ))
  timeout -k 5 "$(( LEFT > 60 ? 25 : LEFT / 3 ))" "${RUN[@]}" build/bench/evoik-bench throughput --robot puma560 --backend threads \
    --precision float --repeat 3 --batch "$BATCH" --quiet 2>&1 | tee "$TMP/bench-threads.log"
  failed_if "${PIPESTATUS[0]}" 0 threads
  RESULT[threads]=$(grep -o 'threads: [0-9]* solves/s' "$TMP/bench-threads.log" | head -1)
else
  echo "no build/bench/evoik-bench: timing evoik batch on $BATCH generated puma560 targets"
  python3 - "$BATCH" > "$TMP/targets.csv" <<'PY'
import math, random, sys
# puma560 (host/robots/puma560.yaml): standard D-H, mm and deg
dh = [(0, -90, 0, -160, 160), (431.8, 0, 149.09, -225, 45), (-20.3, 90, 0, -45, 225),
      (0, -90, 433.07, -180, 180), (0, 90, 0, -125, 125), (0, 0, 56.25, -266, 266)]
def mul(A, B): return [[sum(A[i][k] * B[k][j] for k in range(4)) for j in range(4)] for i in range(4)]
random.seed(1)
print("x,y,z,a,b,c")
for _ in range(int(sys.argv[1])):
    T = [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]
    for a, al, d, lo, hi in dh:
        t, al = math.radians(random.uniform(lo, hi)), math.radians(al)
        ct, st, ca, sa = math.cos(t), math.sin(t), math.cos(al), math.sin(al)
        T = mul(T, [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])
    b = math.asin(max(-1.0, min(1.0, -T[2][0])))
    print("%.6f,%.6f,%.6f,%.6f,%.6f,%.6f" % (T[0][3], T[1][3], T[2][3], math.degrees(math.atan2(T[1][0], T[0][0])),
          math.degrees(b), math.degrees(math.atan2(T[2][1], T[2][2]))))
PY
  for backend in opencl threads; do
    t0=$(date +%s.%N)
    timeout -k 5 "$(( LEFT / 2 ))" "${RUN[@]}" build/host/evoik batch --robot puma560 --targets "$TMP/targets.csv" --out "$TMP/out-$backend.csv" \
      --backend "$backend" --chunk "$BATCH"
    rc=$?
    failed_if "$rc" 1 "$backend"  # (1: some rows not converged, a result)
    t1=$(date +%s.%N)
    RESULT[$backend]=$(awk -v n="$BATCH" -v a="$t0" -v b="$t1" -v rc="$rc" 'BEGIN {printf "%.0f rows/s (evoik batch, exit %d)", n / (b - a), rc}')
  done
fi

section "OpenCL tests (EVOIK_REQUIRE_OPENCL=1; not OpenClLanes: CPU vector widths, a GPU runs one problem a work-item)"
# at most what is left of 290 s less 70 for the sections after; a test run
# cut short says so (its last test named), and the counts are of the tests that ran
LEFT=$(( 290 - ( $(date +%s) - START ) ))
TEST_S=$(( LEFT - 70 > 60 ? LEFT - 70 : (LEFT - 10 < 60 ? LEFT - 10 : 60) ))  # min(LEFT - 10, max(60, LEFT - 70))
ELAPSED_BEFORE_TESTS=$(( $(date +%s) - START ))
if [ "$TEST_S" -lt 20 ]; then
  echo "skipped: $(( $(date +%s) - START )) s used"
  RESULT[tests]="not run (no time left)"
else
  # the backend's own suites first (two thirds of the time), then the CLI's and the rest: a run cut short by
  # the drivers' compiles (a program per configuration) still has the core's results
  CORE='OpenClBackend.*:*OpenClParity*:*OpenClEquivalence*:*OpenClChildren*:*OpenClKernel*:OpenClSolver.*'
  CORE_S=$(( TEST_S * 2 / 3 ))
  EVOIK_REQUIRE_OPENCL=1 timeout -k 5 "$CORE_S" "${RUN[@]}" build/tests/evoik_tests --gtest_filter="$CORE" > "$TMP/tests.log" 2>&1
  TESTS_RC=$?
  [ "$TESTS_RC" -eq 137 ] && TESTS_RC=124  # (killed after -k: cut short all the same)
  CORE_RC=$TESTS_RC
  # the pass that was cut short, its limit and its last test (the core's, where both were)
  CUT=
  [ "$TESTS_RC" -eq 124 ] && CUT="the core tests at $CORE_S s (last: $(grep -o '^\[ RUN      \] .*' "$TMP/tests.log" | tail -1 | cut -c14-))"
  LEFT_S=$(( TEST_S - ( $(date +%s) - START ) + ELAPSED_BEFORE_TESTS ))
  if [ "$LEFT_S" -ge 10 ]; then
    EVOIK_REQUIRE_OPENCL=1 timeout -k 5 "$LEFT_S" "${RUN[@]}" build/tests/evoik_tests \
      --gtest_filter="*OpenCl*:*opencl*:-OpenClLanes.*:$CORE" > "$TMP/tests-rest.log" 2>&1
    REST_RC=$?
    [ "$REST_RC" -eq 137 ] && REST_RC=124
    [ "$REST_RC" -eq 124 ] && [ -z "$CUT" ] &&
      CUT="the other tests at $LEFT_S s (last: $(grep -o '^\[ RUN      \] .*' "$TMP/tests-rest.log" | tail -1 | cut -c14-))"
    cat "$TMP/tests-rest.log" >> "$TMP/tests.log"
    [ "$TESTS_RC" -eq 0 ] && TESTS_RC=$REST_RC
  else
    echo "the other OpenCL tests: skipped (no time left)" | tee -a "$TMP/tests.log"
  fi
  grep -E '^\[ *(OpenCL|parity|equiv|  FAILED|  PASSED|==========)' "$TMP/tests.log" | cut -c1-200 | head -60
  PASSED=$(grep -c '^\[       OK \]' "$TMP/tests.log")
  FAILED=$(grep -cE '^\[  FAILED  \] .*\([0-9]+ ms\)$' "$TMP/tests.log")
  # each pass: its failures, or an exit other than 0 or its time's cut (a crash prints no FAILED line)
  [ "$CORE_RC" -eq 124 ] || failed_if "$CORE_RC"
  [ "${REST_RC:-0}" -eq 124 ] || failed_if "${REST_RC:-0}"
  [ "$FAILED" -eq 0 ] || STATUS=1
  case $TESTS_RC in
    0) RESULT[tests]="exit 0: $PASSED passed, $FAILED failed" ;;
    124) RESULT[tests]="cut short: $CUT; $PASSED passed, $FAILED failed" ;;
    *) RESULT[tests]="exit $TESTS_RC: $PASSED passed, $FAILED failed" ;;
  esac
  if [ "$TESTS_RC" -ne 0 ]; then
    echo "--- failures (all of them in gpu-check/tests.log):"
    grep -B2 -A12 'Failure$\|Failure\b' "$TMP/tests.log" | cut -c1-300 | head -60
    [ -s "$TMP/tests.log" ] || echo "(evoik_tests printed nothing)"
  fi
fi

section "kernel variants (opencl only, batch $BATCH)"
# The same bench with the kernel built otherwise, to choose by measurement;
# each prints the driver's registers and local memory (-cl-nv-verbose) too.
# bench/ptx-resources.sh's offline estimates (clang 14 + ptxas, sm_90, 6
# joints, float, m = 16 and 24 alike, 2026-12-17; registers / stack bytes /
# spill bytes):
#   default     164 / 2,888 / 0 (160 before the prismatic step unit, the
#               same day)
#   maxrreg128  -cl-nv-maxrregcount=128: more resident work-items (at 164
#               registers 12 warps per SM, at 128 16), some spills
#   inline      -DEVK_INLINE=1, every function always_inline: 208 / 1,992 / 0
#               (on PoCL it cost 3 % more instructions)
#   unroll      -DEVK_UNROLL=1, joint loops and 6 x 6 algebra unrolled:
#               236 / 984 / 0 (a third of the local memory)
# and the default kernel at m = 24 (--population 24, the paper's and evoik's
# default before 2026-12-17): on the CPU m = 16 does a fifth fewer
# instructions a solve, but takes more generations (dispatches) a batch.
for variant in m24 maxrreg128 inline unroll; do
  LEFT=$(( 290 - ( $(date +%s) - START ) ))
  if [ "$LEFT" -lt 30 ] || [ ! -x build/bench/evoik-bench ]; then
    echo "$variant: skipped ($(( $(date +%s) - START )) s used)"
    continue
  fi
  EXTRA=()
  case $variant in
    m24) VOPT=; EXTRA=(--population 24) ;;
    maxrreg128) VOPT=-cl-nv-maxrregcount=128 ;;
    inline) VOPT=-DEVK_INLINE=1 ;;
    unroll) VOPT=-DEVK_UNROLL=1 ;;
  esac
  echo "$variant (${VOPT:-${EXTRA[*]}}):"
  CUDA_CACHE_DISABLE=1 EVOIK_OPENCL_OPTIONS="$VOPT $NV_VERBOSE" EVOIK_OPENCL_BUILD_LOG=1 timeout -k 5 "$(( LEFT > 80 ? 25 : LEFT - 5 ))" \
    "${RUN[@]}" build/bench/evoik-bench throughput --robot puma560 --backend opencl --batch "$BATCH" --quiet "${EXTRA[@]}" \
    > "$TMP/bench-$variant.log" 2>&1
  grep -iE 'registers|spill|stack' "$TMP/bench-$variant.log" | sed 's/^/  /' | head -6
  grep -E 'opencl' "$TMP/bench-$variant.log" | tail -1
  RESULT[$variant]=$(grep -o 'opencl: [0-9]* solves/s' "$TMP/bench-$variant.log" | head -1)
  [ -n "${RESULT[$variant]}" ] || echo "  no result: $(grep -v '^ *$' "$TMP/bench-$variant.log" | tail -1 | cut -c1-300)"
done

section "reachability map (evoik reach, puma560, 80 mm voxels, 26 orientations, cap 100)"
for backend in opencl threads; do
  LEFT=$(( 290 - ( $(date +%s) - START ) ))
  if [ "$LEFT" -lt 20 ]; then
    echo "$backend: skipped ($(( $(date +%s) - START )) s used)"
    continue
  fi
  timeout -k 5 "$(( LEFT > 45 ? 40 : LEFT - 5 ))" "${RUN[@]}" build/host/evoik reach --robot puma560 --voxel 80 --backend "$backend" \
    --json --out "$TMP/map-$backend.csv" > "$TMP/reach-$backend.json" 2>&1
  rc=$?
  failed_if "$rc" 0 "$backend"
  grep -E '"(backend|voxels|voxels_reached|targets_solved|targets_reached|time_s|targets_per_s)"' "$TMP/reach-$backend.json" | sed 's/^/  /'
  RESULT[reach_$backend]="exit $rc: $(grep -o '"targets_per_s": [0-9.]*' "$TMP/reach-$backend.json" | grep -o '[0-9.]*$' | cut -d. -f1) targets/s, $(grep -o '"targets_reached": [0-9]*' "$TMP/reach-$backend.json" | grep -o '[0-9]*$') reached"
done
if [ -f "$TMP/map-opencl.csv" ] && [ -f "$TMP/map-threads.csv" ]; then
  echo "voxels whose count differs between the backends: $(paste -d, "$TMP/map-opencl.csv" "$TMP/map-threads.csv" | awk -F, 'NR > 1 && $7 != $15' | wc -l)"
fi

section "giving up early (evoik-bench stall, puma560, targets past the limits, opencl, stalls 25 and 100)"
LEFT=$(( 290 - ( $(date +%s) - START ) ))
if [ "$LEFT" -lt 25 ] || [ ! -x build/bench/evoik-bench ]; then
  echo "skipped ($(( $(date +%s) - START )) s used)"
else
  timeout -k 5 "$(( LEFT > 35 ? 30 : LEFT - 5 ))" "${RUN[@]}" build/bench/evoik-bench stall --robots puma560 --targets "${GPU_CHECK_STALL_TARGETS:-20000}" \
    --stalls 25,100 --backend opencl --quiet > "$TMP/stall.md" 2>&1
  rc=$?
  failed_if "$rc"
  sed 's/^/  /' "$TMP/stall.md" | cut -c1-200
  # per row: stall, seconds, speed-up (columns 3, 9 and 11 of the table)
  RESULT[stall]="exit $rc: $(awk -F'|' 'NR > 2 && NF > 10 { gsub(/ /, ""); printf "%s%s %s s (x%s)", sep, $3, $9, $11; sep = "; " }' "$TMP/stall.md")"
fi

section "single solves through evoik serve (puma560, 200 requests near one pose; time_us of each)"
awk 'BEGIN { for (i = 0; i < 200; i++) printf "{\"id\":%d,\"target\":{\"position\":[%.1f,360,700],\"zyx\":[30,15,-60]}}\n", i, -300 + 0.2 * i }' \
  > "$TMP/requests.jsonl"
for backend in opencl threads; do
  LEFT=$(( 290 - ( $(date +%s) - START ) ))
  if [ "$LEFT" -lt 15 ]; then
    echo "$backend: skipped ($(( $(date +%s) - START )) s used)"
    continue
  fi
  timeout -k 5 "$(( LEFT > 30 ? 25 : LEFT - 5 ))" "${RUN[@]}" build/host/evoik serve --robot puma560 --backend "$backend" \
    < "$TMP/requests.jsonl" > "$TMP/answers-$backend.jsonl" 2> "$TMP/serve-$backend.err"
  rc=$?
  failed_if "$rc" 0 "$backend"
  head -1 "$TMP/answers-$backend.jsonl" | cut -c1-200 | sed 's/^/  /'
  MEDIAN=$(grep -o '"time_us":[0-9.e+-]*' "$TMP/answers-$backend.jsonl" | cut -d: -f2 | sort -g | awk '{ v[NR] = $1 } END { if (NR) print v[int((NR + 1) / 2)] }')
  CONVERGED=$(grep -c '"converged":true' "$TMP/answers-$backend.jsonl")
  RESULT[serve_$backend]="exit $rc: median ${MEDIAN:-?} us a solve, $CONVERGED of 200 converged"
  echo "  ${RESULT[serve_$backend]}"
done

# 0 where every test that ran passed and every program exited as expected, 1 where some did not (the summary says
# which), 2 where the check could not start (above); a run cut short by its time is no failure: the summary says so
exit "$STATUS"  # (the summary: finish, on EXIT)

