#!/usr/bin/env bash
# Downloads CMU subject 35 (walking and jogging) from the CMU Graphics Lab Motion Capture
# Database and builds the folder tclvm reads (the layout of ../shared/data/cmu35):
#   DIR/35.asf              the skeleton, as published
#   DIR/35_01.amc           trial 1 as captured (120 fps)
#   DIR/30fps/35_NN.amc     the 33 trials 01-34 without 27, every 4th frame, renumbered from 1
#   DIR/captured/35_NN.amc  the other trials as captured (120 fps)
# For users with internet access; never run in CI or tests (they use the generated gait).
#
# Usage: scripts/download_cmu35.sh [DIR]     (default: data/cmu35)
# Env:   TCLVM=path/to/tclvm (default build/tools/tclvm, built by scripts/build.sh)
#
# Checks:
#  - 35.asf and 35_01.amc: SHA-256 of the files as published (the copies the project was
#    developed against).
#  - the other trials: their 120 fps originals were not available to the project, so no
#    checksum of them is recorded. What is checked is what the experiments read: the
#    30 fps file that `tclvm resample --every 4` makes from each download must hash to the
#    value below, which is the hash of the same writer's output for the reference 30 fps
#    trial (so every channel value matches the reference to the last printed digit).
#    These hashes depend on tclvm's AMC writer (format_amc); if it ever changes, they must
#    be recomputed (see the README).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dest=${1:-$root/data/cmu35}
tclvm=${TCLVM:-$root/build/tools/tclvm}
base=${CMU35_BASE_URL:-http://mocap.cs.cmu.edu/subjects/35}  # override only to test against a local mirror

if [ ! -x "$tclvm" ]; then
  echo "download_cmu35: $tclvm not found; build first (scripts/build.sh) or set TCLVM=path/to/tclvm" >&2
  exit 1
fi
if command -v curl >/dev/null; then
  fetch() { curl -fsSL --retry 3 -o "$2" "$1"; }
elif command -v wget >/dev/null; then
  fetch() { wget -q -O "$2" "$1"; }
else
  echo "download_cmu35: needs curl or wget" >&2
  exit 1
fi

declare -A published=(
  [35.asf]=2a8e2eda3c0d7d828566b2a9a8ab36b2b8b3864110574e8b73c8f069fded416c
  [35_01.amc]=0743f4ea48e7e199cd56b2810b5ce81f8ede08d32ff79aa4e363c44cc4fe33aa
)
declare -A resampled=(
  [35_01.amc]=4e3d54abddfedde8c73958609b8b206410926f32caee5446f09351e9182acec5
  [35_02.amc]=f7d7e995445e305c224e823cfa056740ef14db57cd241eb9fa2b1fb33ebd084e
  [35_03.amc]=e08b15bbab7fb0ba424034ccbe73a4444a2c396a10c8f5a3cb75c08ca41a6f18
  [35_04.amc]=13c764e26c178cd0786171c43b3839caf54ca7cd248a67b6d8350bd7996ddfe5
  [35_05.amc]=a0d71f13a7b9e56b7ab8c7633e0e1d44baaaf2e350d5c106cf00d5b0e61eca50
  [35_06.amc]=1d9607c35f89f1def3d3c39c3409b52a4be268382fe6486daee0aa3ae443cc1d
  [35_07.amc]=514e0fb2e40382de49ae1817aab860ed2594d866490ad99194d25dad24d7cefb
  [35_08.amc]=0116ac92d2901334b110b3be3e4582d69ec7a8cbaa292ba98465160ab77fa847
  [35_09.amc]=90179aa4656775c10118c9d05bd86ce2f769a98ccb25bfd0856faa0cc355d8de
  [35_10.amc]=0f4f7e821d31c65ebdb1cf6d33a8a53c815736a0c2a2b9a5b68e9d8e71b2f4f9
  [35_11.amc]=e78a0a2f7dee35811b2255fe66f7fa93d6474ebe9e11fb977a47878d30e599cf
  [35_12.amc]=f50504ffc195129935b19f0a5f995c26ad70365b2fb16eb4619363664d71a487
  [35_13.amc]=597141e81307bbf90ff5ee0288b99fb99d756217f8f4093dc42bf0cc9d073e93
  [35_14.amc]=9c9b2261f638346e564de0773ae35884076c25f973f734a150ca28fb65547fd6
  [35_15.amc]=190841cbb9f3842e8d0e81e57e78643da3503d8f69fbcc1a97dd876e3ab578f4
  [35_16.amc]=80428f4d987d2449957119522af7146f2ce9d9cc39f178fdb2960c42fcffe9ae
  [35_17.amc]=3eddc089b7c237774abbf1203df48202a80620428dfa2b42d7664cbf30ff4a13
  [35_18.amc]=b91697adb444f08ca18cbe590af393853fb3323dda100d35dcf703d8b3fb0778
  [35_19.amc]=09b8c1adb757113ab320a10cbeb00272f36f43499509e35d49bd8e6c11bd4a9c
  [35_20.amc]=3428ccc1244b5a8033d0031db8681596546d95146ac0e57cf1a983d56d1cf3a0
  [35_21.amc]=cdc59a4eed56e127ca781f5555b777668ccaea3a598aaa29d89c1a5439d37fe5
  [35_22.amc]=4bd76058f931b5001ec7c8cbeb4603375953237dc5dd767584c547ddad617036
  [35_23.amc]=03c15a63036a5e8fb300c57c9a9ef9d43d17762123ab9d97c6ba1afa5179f468
  [35_24.amc]=23d28094245c9b3c249deb200240ec51d7589ad78cd9e7ade5a068a86d3824e1
  [35_25.amc]=cc8f9bc693122f79ada12e3f8bacdea873d3e084e27b165de2dc285099eed80c
  [35_26.amc]=f9940bc2bdbab5edcfac5464a83b498904621f2e409fa0b611d373af776e7771
  [35_28.amc]=f4b9d952158a9cf9e297efa5d914c3166bc4ac1fce177f65a1ca4973773c3b6b
  [35_29.amc]=900bfb88e52754fd7b11f594b0a928cd653cd9a33f239e6950f23348633ef5d8
  [35_30.amc]=6ae644b94a0e1139a6e4a7ea4fd7e1a8772c142f053b56677516d3945c59d12a
  [35_31.amc]=bcaefc2615b9a53c8d535c6ff7cba4fb2c7cd179810c97454f1225021fab6ee3
  [35_32.amc]=65a31082e0a1082268dc8367730507f736ccfb81bb82c942a11437913b5036cf
  [35_33.amc]=df67a90d3eff94df2b349cb6a107857f5327959ce165e16246cf5baba1e456a8
  [35_34.amc]=5fc3311711750d168b761c35b2f702f0a88267009165df2a4c19a4cd4a292e29
)

sha() { sha256sum "$1" | cut -d' ' -f1; }
check() {  # file expected-hash what
  local got
  got=$(sha "$1")
  if [ "$got" != "$2" ]; then
    echo "download_cmu35: $1: SHA-256 $got, expected $2 ($3)" >&2
    exit 1
  fi
}

mkdir -p "$dest/30fps" "$dest/captured"
get() {  # name target
  if [ ! -s "$2" ]; then
    echo "downloading $base/$1"
    fetch "$base/$1" "$2.part"
    mv "$2.part" "$2"
  fi
}

get 35.asf "$dest/35.asf"
check "$dest/35.asf" "${published[35.asf]}" "the published skeleton"
for n in 01 02 03 04 05 06 07 08 09 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 28 29 30 31 32 33 34; do
  name=35_$n.amc
  captured=$dest/captured/$name
  [ "$n" = 01 ] && captured=$dest/35_01.amc
  get "$name" "$captured"
  [ -n "${published[$name]:-}" ] && check "$captured" "${published[$name]}" "trial $n as published"
  "$tclvm" resample --asf "$dest/35.asf" --amc "$captured" --every 4 --out "$dest/30fps/$name" >/dev/null
  check "$dest/30fps/$name" "${resampled[$name]}" "trial $n at 30 fps, every 4th frame of the capture"
done
echo "download_cmu35: $dest holds 35.asf, 35_01.amc and 33 trials in 30fps/ (all checksums match)"
echo "use it with: --data $dest   (or TCLVM_DATA=$dest)"
