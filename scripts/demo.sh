#!/usr/bin/env bash
# The main job of posesynth on bundled data, from a fresh machine: installs
# what is missing, builds, generates a small occluded LM-O-like test set and
# a train set from the bundled LM-O models (data/lmo/models), trains a small
# forest, estimates every pose with Brachmann et al. 2014's energy and inlier
# refinement, evaluates, prints the per-object table and writes overlays
# (ground truth green, estimate blue); then the same with the learned CNN
# energy of Krull et al. 2015 (the trained weights in models/, see
# models/README.md), on the same forest and hypotheses. Sizes:
# configs/demo.flags. Last, the shipped LM-O forest on the 3 bundled real
# frames (their colours, a depth made from their ground truth).
#
#   bash scripts/demo.sh            # output in demo_out/
#   DEMO_OUT=/tmp/demo bash scripts/demo.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
bin="${POSESYNTH_BUILD_DIR:-build}"
out="${DEMO_OUT:-demo_out}"
flags=configs/demo.flags
threads="$(nproc)"
mkdir -p "${out}"
export LP_NUM_THREADS=0
# libgomp's threads sleep instead of spinning between torch's parallel
# regions: on cores shared with other processes (tests run two at a time)
# spinning made two torch threads 5x slower than one (docs/performance.md).
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"

# The forest trains on cluttered tables like the test's (other seed): on
# 640x480 scenes it segments and regresses markedly better than when trained
# on views of each object alone (docs/forest.md).
echo "== 1/7 generating the train split (60 cluttered tables, 8 views each)"
"${bin}/posesynth_generate" --flagfile="${flags}" --synth_split=test \
  --synth_split_name=train --synth_num_scenes=60 --synth_images_per_scene=8 \
  --synth_seed=2 --synth_output_dir="${out}/data"
echo "== 2/7 generating the occluded test split"
"${bin}/posesynth_generate" --flagfile="${flags}" --synth_split=test \
  --synth_output_dir="${out}/data"
echo "== 3/7 training the forest"
"${bin}/posesynth_train_forest" --flagfile="${flags}" \
  --forest_dataset="${out}/data" --forest_output="${out}/forest.bin"
echo "== 4/7 estimating (energy brachmann, refinement inlier), per-object table"
"${bin}/posesynth_estimate" --flagfile="${flags}" --dataset="${out}/data" \
  --split=test --forest="${out}/forest.bin" --threads="${threads}" \
  --output="${out}/results.csv" --overlays="${out}/overlays"
echo "== 5/7 evaluating"
# posesynth_estimate has printed percent correct per object and by occlusion
# bin; posesynth_eval adds the BOP errors and writes the tables and plots.
"${bin}/posesynth_eval" --dataset="${out}/data" --split=test \
  --results="${out}/results.csv" --out="${out}/eval" | tee "${out}/eval.txt"
echo "== 6/7 the same with the learned energy (models/cnn_demo_lmo.pscnn)"
"${bin}/posesynth_estimate" --flagfile="${flags}" --dataset="${out}/data" \
  --split=test --forest="${out}/forest.bin" --threads="${threads}" \
  --energy=cnn --cnn_weights=models/cnn_demo_lmo.pscnn \
  --output="${out}/results_cnn.csv" > "${out}/estimate_cnn.txt"
"${bin}/posesynth_eval" --dataset="${out}/data" --split=test \
  --results="${out}/results_cnn.csv" --out="${out}/eval_cnn" \
  > "${out}/eval_cnn.txt"
# And the CNN judging Brachmann's search: Brachmann's energy scores and
# refines the hypotheses, the CNN chooses among the refined ones.
"${bin}/posesynth_estimate" --flagfile="${flags}" --dataset="${out}/data" \
  --split=test --forest="${out}/forest.bin" --threads="${threads}" \
  --energy=cnn --cnn_weights=models/cnn_demo_lmo.pscnn \
  --search_energy=brachmann --output="${out}/results_cascade.csv" \
  > "${out}/estimate_cascade.txt"
"${bin}/posesynth_eval" --dataset="${out}/data" --split=test \
  --results="${out}/results_cascade.csv" --out="${out}/eval_cascade" \
  > "${out}/eval_cascade.txt"
echo "percent correct on the same instances, forest and hypotheses:"
for row in "brachmann:eval" "cnn:eval_cnn" "cnn,search=brachmann:eval_cascade"; do
  awk -v energy="${row%%:*}" '/^all instances/{
    printf "  energy %-22s %5s of %5s instances correct, %6s %%\n", energy, $3, $4, $5}' \
    "${out}/${row##*:}.txt"
done
echo "overlays: ${out}/overlays/ (e.g. ${out}/overlays/$(ls "${out}/overlays" | head -1))"
echo "== 7/7 real frames: the shipped LM-O bundle (models/lmo: its forest, settings, models)"
echo "   on the 3 bundled real LM-O frames, their colours with a depth made from"
echo "   their ground truth (posesynth_stand_in_depth; docs/transfer.md)"
"${bin}/posesynth_stand_in_depth" --dataset=data/lmo \
  --output_dir="${out}/real" > "${out}/stand_in_depth.txt" 2>&1
"${bin}/posesynth_estimate" --bundle=models/lmo \
  --dataset="${out}/real" --split=test \
  --threads="${threads}" --output="${out}/results_real.csv" \
  --overlays="${out}/overlays_real" > "${out}/estimate_real.txt" 2>&1
awk '/^all instances/{printf "  %s of %s real-colour instances correct, %s %%\n", $3, $4, $5}' \
  "${out}/estimate_real.txt"
echo "overlays: ${out}/overlays_real/"
