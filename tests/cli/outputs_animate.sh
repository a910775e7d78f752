#!/usr/bin/env bash
# tsgflow animate (docs/outputs.md): a movie of a run, one frame per output row at
# 800 x 800 pixels, from trajectory.csv or results.h5; ffprobe counts the frames.
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
command -v ffmpeg > /dev/null && command -v ffprobe > /dev/null || { echo "FAIL: no ffmpeg"; exit 1; }
model=$src/tests/cli/data/prism_water.yaml
frames() { ffprobe -v error -count_frames -select_streams v:0 \
  -show_entries stream=nb_read_frames,width,height -of csv=p=0 "$1"; }
"$bin" run "$model" -o C --t-end 0.2 --quantities positions,tensions --quiet; ok test $? -eq 0
"$bin" animate C --fps 10 > C.out; ok test $? -eq 0
ok test "$(frames C/run.mp4)" = "800,800,21"
ok test ! -d C/.frames
"$bin" run "$model" -o H --t-end 0.1 --output-format hdf5 --quiet; ok test $? -eq 0
"$bin" animate H -o H/run.gif --view z; ok test $? -eq 0
ok test "$(frames H/run.gif)" = "800,800,11"
"$bin" animate nowhere 2> bad.err; ok test $? -eq 2
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
