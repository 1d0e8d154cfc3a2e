#!/usr/bin/env bash
# Prints the OpenBLAS kernels to use on this CPU (OPENBLAS_CORETYPE), or
# nothing where OpenBLAS's own choice stands. Debian 12's OpenBLAS (0.3.21)
# predates AMD's AVX-512 (Zen 4 and 5) and runs its Haswell (AVX2) kernels
# there; its SkylakeX (AVX-512) kernels, which later OpenBLAS versions choose
# on these CPUs, factorise the mechanics' Jacobian about 17 % faster (MUMPS).
set -euo pipefail
grep -q -m1 "vendor_id.*AuthenticAMD" /proc/cpuinfo 2>/dev/null || exit 0
flags=$(grep -m1 "^flags" /proc/cpuinfo)
for f in avx512f avx512dq avx512bw avx512vl; do
  [[ " $flags " == *" $f "* ]] || exit 0
done
echo SkylakeX
