#!/usr/bin/env bash
# Issue 20: a SIMD target of the tile stages (raster.h, simd_targets) forced with KAITEN_SIMD
# renders the very bytes of the scalar reference: the benchmark's frames (9k at 1, 4 and 8
# samples, 262k at 1080p, 576 large triangles at 4K) compared byte for byte, and every
# example and tutorial golden at --fail 0 (not one 8-bit step). Exit 77 (a skip) when this CPU cannot run TARGET.
#   simd.sh KAITEN TARGET        from the source folder
#   simd.sh KAITEN --isolation   no instruction wider than the baseline outside the kernels
set -euo pipefail
kaiten=$1
target=$2
fail() { echo "simd: $*" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

if [[ $target == --isolation ]]; then
  # Each target's instructions are turned on by a pragma for its own namespace only: a
  # function anywhere else that uses AVX (VEX-coded, ymm, zmm) or SSE4 instructions would
  # crash an older CPU. The check must see them where they belong, or it sees nothing.
  command -v objdump >/dev/null || fail "objdump (binutils) is needed for this check"
  objdump -d --no-show-raw-insn -C "$kaiten" | awk '
    /^[0-9a-f]+ <.*>:$/ { fn = $0; next }
    NF >= 2 {
      op = $2
      avx = (op ~ /^v[a-z]/ || $0 ~ /%[yz]mm/)
      sse4 = (op ~ /^(pblendvb|blendvp[sd]|blendp[sd]|ptest|pmov[sz]x[a-z]*|pmins[bd]|pmaxs[bd]|pminu[wd]|pmaxu[wd]|pmulld|pcmpeqq|pcmpgtq|round[ps][sd]|insertps|pextr[bdq]|pinsr[bdq]|extractps|dpp[sd]|packusdw|popcnt|crc32[a-z]*)$/)
      if (avx) { if (fn ~ /pipeline::(avx2|avx512)::/) seen_avx = 1; else bad[fn] = op }  # the rasterizer'"'"'s kernels and FLIP'"'"'s (pipeline::<target>::flip)
      else if (sse4) { if (fn ~ /pipeline::(sse4|avx2|avx512)::/) seen_sse4 = 1; else bad[fn] = op }
    }
    END {
      n = 0
      for (f in bad) { print "simd: " bad[f] " outside the dispatched kernels, in " f > "/dev/stderr"; n++ }
      if (!seen_avx || !seen_sse4) { print "simd: found no AVX or no SSE4 code in the kernels: the check cannot see them" > "/dev/stderr"; n++ }
      exit n > 0
    }' || exit 1
  echo "simd: AVX and SSE4 instructions only inside the kernels of their targets"
  exit 0
fi

listed=$("$kaiten" bench --targets) || fail "kaiten bench --targets failed"
if [[ $target == scalar ]]; then  # a target that is not there: one message, nothing written
  for bad in avx9 AVX2; do
    if KAITEN_SIMD=$bad "$kaiten" bench --frames 1 --output "$work/bad.png" >"$work/bad.log" 2>&1; then fail "KAITEN_SIMD=$bad was accepted"; fi
    grep -q "KAITEN_SIMD=$bad: no such target (targets scalar" "$work/bad.log" || fail "KAITEN_SIMD=$bad: $(cat "$work/bad.log")"
    [[ ! -e $work/bad.png ]] || fail "KAITEN_SIMD=$bad wrote its output"
  done
fi
state=$(awk -v t="$target" '$1 == t { print $2 }' <<<"$listed")
[[ -n $state ]] || fail "no target '$target' in: $(tr '\n' ' ' <<<"$listed")"
if [[ $state == no ]]; then
  echo "simd: this CPU cannot run $target: skipped"
  exit 77
fi
n=0
# The last: triangles hundreds of pixels wide, whose edge functions need 64-bit lanes (the
# others fit 32-bit ones).
for args in "--samples 1" "--samples 4" "--samples 8" "--torus 512x256 --size 1920x1080" "--torus 24x12 --size 3840x2160 --samples 4"; do
  n=$((n + 1))
  KAITEN_SIMD=scalar "$kaiten" bench --frames 2 $args --no-encode --output "$work/scalar-$n.png" >"$work/scalar.log"
  KAITEN_SIMD=$target "$kaiten" bench --frames 2 $args --no-encode --output "$work/$target-$n.png" >"$work/$target.log"
  grep -q "simd=$target " "$work/$target.log" || fail "KAITEN_SIMD=$target: bench reports $(grep -o 'simd=[a-z0-9]*' "$work/$target.log")"
  cmp -s "$work/scalar-$n.png" "$work/$target-$n.png" || fail "bench $args: $target's frame differs from the scalar reference's"
done
# ꟻLIP's filters on this target (pipeline::<target>::flip): the same values and error map as
# the scalar reference's, for a pair that differs visibly.
for who in scalar "$target"; do
  KAITEN_SIMD=$who "$kaiten" diff tests/data/flip/a4.png tests/data/flip/a1.png --metric flip -o "$work/flip-$who.png" >"$work/flip-$who.txt" 2>&1 || true
  [[ -s $work/flip-$who.png ]] || fail "KAITEN_SIMD=$who: kaiten diff --metric flip wrote no error map: $(cat "$work/flip-$who.txt")"
done
cmp -s "$work/flip-scalar.txt" "$work/flip-$target.txt" && cmp -s "$work/flip-scalar.png" "$work/flip-$target.png" ||
  fail "$target: ꟻLIP's values or error map differ from the scalar reference's"
check() {
  KAITEN_SIMD=$target "$kaiten" verify "$@" --fail 0 --hardfail 0 >"$work/verify.log" 2>&1 ||
    { grep -v '^pass' "$work/verify.log" >&2; fail "$target: verify $*"; }
}
check --scenes scenes/examples --golden tests/golden/scenes
for lang in en ja; do check --scenes scenes/tutorial --golden "tests/golden/tutorial/$lang" --lang "$lang"; done
echo "simd: $target renders the benchmark's $n frames as the scalar reference does, every golden exactly, and ꟻLIP's values and map alike"
