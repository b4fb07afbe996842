#!/usr/bin/env bash
# An estimate, without a GPU, of what the generation kernel costs an NVIDIA GPU
# per work-item: registers, stack (local memory) and spills, per joint count
# and precision, for the GPU build (one problem per work-item, EVOIK_W=1).
#
# clang compiles kernels/generation.cl to PTX for the OpenCL-on-NVPTX target,
# linked with libclc's built-ins; ptxas (CUDA toolkit) assembles it for the
# architecture and reports its resources. NVIDIA's driver compiles the same
# source with its own front end and inliner, so the figures are a guide for
# comparing kernel variants, not the driver's: on a GPU, bench/gpu-check.sh
# prints the driver's own (-cl-nv-verbose).
#
# Needs (not project dependencies): clang-14 and libclc-14 (Debian), ptxas.
#   bench/ptx-resources.sh [ARCH]          ARCH: sm_90 (H100, default), sm_80, ...
# Each row is measured for the default build and for the GPU tuning options
# of kernels/evk_common.h (-DEVK_INLINE=1, -DEVK_UNROLL=1).
# Environment: EVOIK_KERNEL_DIR, a folder of kernel files to measure instead
# of kernels/ (as the backend takes it); EVOIK_OPENCL_OPTIONS, build options
# added to every row (as the backend adds them).
set -euo pipefail
# a relative EVOIK_KERNEL_DIR is relative to where the script was started
KDIR=${EVOIK_KERNEL_DIR:-}
[ -n "$KDIR" ] && KDIR=$(cd "$KDIR" && pwd)
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ARCH=${1:-sm_90}
CLANG=${CLANG:-$(command -v clang-14 || command -v clang || true)}
PTXAS=${PTXAS:-$(command -v ptxas || ls /usr/local/cuda/bin/ptxas 2>/dev/null || true)}
CLC=/usr/lib/clc/nvptx64--nvidiacl.bc
M=${EVK_PTX_M:-16}  # children per problem: evoik's default (EVK_PTX_M=24: the paper's)
[ -n "$CLANG" ] || { echo "ptx-resources: no clang (apt-get install clang-14)" >&2; exit 2; }
[ -n "$PTXAS" ] || { echo "ptx-resources: no ptxas (CUDA toolkit; Debian: nvidia-cuda-toolkit)" >&2; exit 2; }
[ -f "$CLC" ] || { echo "ptx-resources: no $CLC (apt-get install libclc-14)" >&2; exit 2; }
TMP=$(mktemp -d /tmp/evoik-ptx.XXXXXX)
trap 'rm -rf "$TMP"' EXIT
# kernels/ first, then EVOIK_KERNEL_DIR's .cl/.h files over them (either kind may be missing there)
cp kernels/*.cl kernels/*.h "$TMP/"
if [ -n "$KDIR" ]; then
  shopt -s nullglob
  for f in "$KDIR"/*.cl "$KDIR"/*.h; do cp "$f" "$TMP/"; done
  shopt -u nullglob
fi
echo "generation kernel, EVK_W=1, m=$M, u=4, standard D-H, analytic Jacobian; $("$CLANG" --version | head -1); $ARCH"
printf '%-6s %-7s %-15s %10s %12s %14s\n' joints real options registers "stack bytes" "spill st/ld"
for n in 4 6 7; do
  for dbl in 0 1; do
  for tuning in "" -DEVK_INLINE=1 -DEVK_UNROLL=1; do
    # the backend's options for a GPU (NVIDIA's devices report correctly rounded float division and sqrt)
    "$CLANG" -x cl -cl-std=CL1.2 -target nvptx64-nvidia-nvcl -O3 -Xclang -finclude-default-header \
      -Xclang -mlink-builtin-bitcode -Xclang "$CLC" -I"$TMP" -DEVK_N=$n -DEVK_M=$M -DEVK_U=4 -DEVK_MODIFIED=0 \
      -DEVK_NUMERIC=0 -DEVK_DOUBLE=$dbl -DEVK_W=1 -cl-fp32-correctly-rounded-divide-sqrt -Wno-everything $tuning ${EVOIK_OPENCL_OPTIONS:-} \
      -S "$TMP/generation.cl" -o "$TMP/g.ptx"
    # clang 14 writes PTX 3.2 for sm_20; the code is the same for newer targets
    sed -i "s/^\.version .*/.version 7.8/; s/^\.target .*/.target $ARCH/" "$TMP/g.ptx"
    INFO=$("$PTXAS" -arch="$ARCH" -v "$TMP/g.ptx" -o "$TMP/g.cubin" 2>&1) || { echo "$INFO" >&2; echo "ptx-resources: ptxas failed" >&2; exit 1; }
    # the generation kernel's block of ptxas's report
    K=$(echo "$INFO" | awk '/Compiling entry function .evk_generation./ {on = 1} on && /Used [0-9]+ registers/ {print; exit} on {print}')
    REGS=$(echo "$K" | grep -o 'Used [0-9]* registers' | grep -o '[0-9]*' | head -1 || true)
    STACK=$(echo "$K" | grep -o '[0-9]* bytes stack frame' | grep -o '^[0-9]*' | head -1 || true)
    SPILL=$(echo "$K" | sed -n 's/.* \([0-9]*\) bytes spill stores, \([0-9]*\) bytes spill loads.*/\1\/\2/p' | head -1 || true)
    printf '%-6s %-7s %-15s %10s %12s %14s\n' "$n" "$([ $dbl = 1 ] && echo double || echo float)" "${tuning:-default}" \
      "${REGS:-?}" "${STACK:-?}" "${SPILL:-?}"
  done
  done
done
