#!/usr/bin/env bash
# The experiment of Krull et al. 2015, Sec. 4 (Fig. 4-5), scaled to a CPU:
#   1. generate occluded scenes of LINEMOD objects 15 and 4 and LM-O-like
#      occlusion test scenes of the 8 LM-O objects (posesynth_generate);
#   2. train a forest for 4 and 15 and one for the LM-O objects
#      (posesynth_train_forest; the paper, too, used different forests for
#      training and testing);
#   3. train the CNN energy on object 15, validated on object 4
#      (posesynth_train_cnn, maximum likelihood, Sec. 3.4);
#   4. estimate the test poses with the same forest and hypotheses (two
#      hypothesis seeds), with Brachmann's energy, the oracle (the truth's
#      error as the energy: the ceiling of every energy on this search, and
#      among Brachmann's refined candidates), the CNN at its initial
#      weights (the chance baseline), the trained CNN and the trained CNN
#      with inlier+ceres refinement (posesynth_estimate), and evaluate each
#      per object and by occlusion bin (posesynth_eval): experiment/table.txt.
# PROTOCOL=paper (default) trains the CNN as the paper: object 15, validated
# on object 4. PROTOCOL=same_objects trains it on the 8 LM-O objects on
# tables of their own (split cnn_train, seed 6; validation split cnn_val,
# seed 7), never the forest's or the test's: where learning is easiest
# (docs/cnn_energy.md).
# Sizes come from configs/small.flags (SCALE=small, CI-sized, plumbing
# only), configs/demo.flags (SCALE=demo: the demo's sizes, tens of minutes
# on 2 cores), configs/paper_cpu.flags (SCALE=paper_cpu: the paper's
# 640x480 images and search, with a forest and a network sized for 2 cores,
# about 70 minutes with THREADS=2) or configs/paper.flags (SCALE=paper).
# LMO_FOREST names a trained forest of the 8 LM-O objects to test with
# instead of training one (SCALE=paper_cpu: models/forest_lmo_transfer.bin
# unless LMO_FOREST is set, empty to train one). THREADS: frames estimated in parallel (default 1; the
# results do not depend on it). Output: ${OUT:-experiment}/.
set -euo pipefail
cd "$(dirname "$0")/.."
scale="${SCALE:-small}"
protocol="${PROTOCOL:-paper}"
flags="configs/${scale}.flags"
# train_tables sizes the forests' training tables, cnn_tables the CNN's and
# test_tables the test's: all as many as configs/<scale>.flags says except
# at the demo's size and paper_cpu's. cnn_search is the search of the CNN's
# training (the chains start at its result) and validation.
train_tables=()
test_tables=()
cnn_search=()
lmo_forest=""
if [[ "${scale}" == demo ]]; then
  train_tables=(--synth_num_scenes=60 --synth_images_per_scene=8)
  cnn_tables=("${train_tables[@]}")
  # 50 test tables of 8 objects: 400 instances.
  test_tables=(--synth_num_scenes=10 --synth_images_per_scene=5)
elif [[ "${scale}" == paper_cpu ]]; then
  # 600 tables for the forest of objects 4 and 15, 120 for the CNN (80 to
  # train on, 50 to validate on); the test: the 400 held-out instances of
  # docs/transfer.md. The same_objects protocol trains and validates (8
  # objects per image) with 60 hypotheses and 5 refined (as
  # models/cnn_lmo_640.pscnn); the paper's protocol (one object per image)
  # with the test's search: with 5 refined its validation stayed at 60% of
  # 25 from step 100 to 1000, with the test's search it moved from 60 to
  # 68% of 50.
  train_tables=(--synth_num_scenes=150 --synth_images_per_scene=4)
  cnn_tables=(--synth_num_scenes=30 --synth_images_per_scene=4)
  test_tables=(--synth_num_scenes=10 --synth_images_per_scene=5)
  if [[ "${protocol}" == same_objects ]]; then
    cnn_search=(--num_hypotheses=60 --inlier_num_refined=5
                --inlier_max_steps=20)
  fi
  lmo_forest=models/forest_lmo_transfer.bin
else
  cnn_tables=()
fi
lmo_forest="${LMO_FOREST-${lmo_forest}}"
out="${OUT:-experiment}"
bin="${POSESYNTH_BUILD_DIR:-build}"
mkdir -p "${out}"
for program in posesynth_generate posesynth_train_forest posesynth_train_cnn \
               posesynth_estimate posesynth_eval; do
  if [[ ! -x "${bin}/${program}" ]]; then
    echo "paper_experiment.sh: ${bin}/${program} missing; run scripts/build.sh" >&2
    exit 1
  fi
done
# libgomp's threads sleep instead of spinning between torch's parallel
# regions (docs/performance.md: spinning on shared cores cost 5x).
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
start=$(date +%s)

lmo_ids=1,5,6,8,9,10,11,12

# The test side (Sec. 4.3, as the paper: another forest for testing): the 8
# LM-O objects, LM-O-like occlusion, one forest and the same hypotheses
# (same seeds) for every energy.
if [[ -z "${lmo_forest}" ]]; then
  "${bin}/posesynth_generate" --flagfile="${flags}" --synth_split=test \
      --synth_split_name=train --synth_models_root=data/lmo --synth_seed=3 \
      "${train_tables[@]}" --synth_output_dir="${out}/lmo"
  "${bin}/posesynth_train_forest" --flagfile="${flags}" \
      --forest_dataset="${out}/lmo" --forest_output="${out}/forest_lmo.bin"
  lmo_forest="${out}/forest_lmo.bin"
elif [[ ! -f "${lmo_forest}" ]]; then
  echo "paper_experiment.sh: LMO_FOREST ${lmo_forest}: no such file" >&2
  exit 1
fi
"${bin}/posesynth_generate" --flagfile="${flags}" --synth_split=test \
    --synth_models_root=data/lmo --synth_occlusion_level=1.0 --synth_seed=4 \
    "${test_tables[@]}" --synth_output_dir="${out}/lmo"

if [[ "${protocol}" == paper ]]; then
  # The CNN's side (Sec. 4.2): a forest for objects 4 and 15, and occluded
  # scenes of both (split "occluded") for the CNN's training (object 15)
  # and validation (object 4). Forests train on cluttered tables like the
  # scenes they are used on (split "train", other seeds).
  "${bin}/posesynth_generate" --flagfile="${flags}" --synth_split=test \
      --synth_split_name=train --synth_models_root=data/lm_extra \
      --synth_obj_ids=4,15 --synth_distractor_roots=data/lmo \
      --synth_seed=5 "${train_tables[@]}" --synth_output_dir="${out}/lm_extra"
  "${bin}/posesynth_generate" --flagfile="${flags}" --synth_split=test \
      --synth_split_name=occluded --synth_models_root=data/lm_extra \
      --synth_obj_ids=4,15 --synth_distractor_roots=data/lmo \
      --synth_seed=2 "${cnn_tables[@]}" --synth_output_dir="${out}/lm_extra"
  "${bin}/posesynth_train_forest" --flagfile="${flags}" \
      --forest_dataset="${out}/lm_extra" --forest_obj_ids=4,15 \
      --forest_eval_split=occluded --forest_output="${out}/forest_lm_extra.bin"
  cnn_data=(--cnn_train_dataset="${out}/lm_extra" --cnn_train_split=occluded
            --cnn_train_obj_ids=15 --cnn_val_dataset="${out}/lm_extra"
            --cnn_val_split=occluded --cnn_val_obj_ids=4
            --cnn_forest="${out}/forest_lm_extra.bin")
elif [[ "${protocol}" == same_objects ]]; then
  "${bin}/posesynth_generate" --flagfile="${flags}" --synth_split=test \
      --synth_split_name=cnn_train --synth_models_root=data/lmo \
      --synth_seed=6 "${cnn_tables[@]}" --synth_output_dir="${out}/lmo"
  "${bin}/posesynth_generate" --flagfile="${flags}" --synth_split=test \
      --synth_split_name=cnn_val --synth_models_root=data/lmo \
      --synth_seed=7 "${test_tables[@]}" --synth_output_dir="${out}/lmo"
  cnn_data=(--cnn_train_dataset="${out}/lmo" --cnn_train_split=cnn_train
            --cnn_train_obj_ids="${lmo_ids}" --cnn_val_dataset="${out}/lmo"
            --cnn_val_split=cnn_val --cnn_val_obj_ids="${lmo_ids}"
            --cnn_forest="${lmo_forest}")
else
  echo "paper_experiment.sh: PROTOCOL is paper or same_objects" >&2
  exit 1
fi
"${bin}/posesynth_train_cnn" --flagfile="${flags}" "${cnn_data[@]}" \
    "${cnn_search[@]}" --cnn_output_dir="${out}/cnn"

# Every row on the same forest and the same hypotheses (--seed); every
# annotated object a target of BOP 2019's score.
python3 scripts/bop_targets_from_gt.py "${out}/lmo" test "${out}/targets.json"
rows=()
estimate() {  # name, seed, flags...
  local name="$1" seed="$2"
  shift 2
  "${bin}/posesynth_estimate" --flagfile="${flags}" \
      --dataset="${out}/lmo" --split=test --forest="${lmo_forest}" \
      --seed="${seed}" --threads="${THREADS:-1}" \
      --output="${out}/results_${name}_seed${seed}.csv" "$@"
  "${bin}/posesynth_eval" --dataset="${out}/lmo" --split=test \
      --results="${out}/results_${name}_seed${seed}.csv" \
      --out="${out}/eval_${name}_seed${seed}" \
      --targets="${out}/targets.json" --threads="${THREADS:-1}" \
      > "${out}/table_${name}_seed${seed}.txt"
  rows+=("${name}_seed${seed}")
}
for seed in 1 2; do
  estimate brachmann "${seed}" --energy=brachmann
  # The search's ceiling: the truth's error as the energy (a diagnostic), on
  # the whole search and among Brachmann's refined candidates.
  estimate oracle "${seed}" --energy=oracle
  estimate oracle_among_brachmann "${seed}" --energy=oracle \
      --search_energy=brachmann
  estimate cnn_initial "${seed}" --energy=cnn \
      --cnn_weights="${out}/cnn/cnn_initial_weights.pscnn"
  estimate cnn_trained "${seed}" --energy=cnn \
      --cnn_weights="${out}/cnn/cnn_weights.pscnn"
  estimate cnn_trained_inlier_ceres "${seed}" --energy=cnn \
      --cnn_weights="${out}/cnn/cnn_weights.pscnn" --refinement=inlier+ceres
done

# One table: percent correct per object, over all instances, and per
# occlusion bin (the paper's biggest gain: 50-60%).
{
  printf "%-32s" "row"
  awk '/^obj [0-9]+ /{printf " %7s", "obj" $2} /^all instances/{printf " %7s", "all"}
       /^[0-9]+-[0-9]+%/{printf " %7s", $1} /^all targets/{printf " %7s", "AR"}' \
    "${out}/table_${rows[0]}.txt"
  echo
  for row in "${rows[@]}"; do
    printf "%-32s" "${row}"
    awk '/^obj [0-9]+ /{printf " %7.1f", $NF} /^all instances/{printf " %7.1f", $NF}
         /^[0-9]+-[0-9]+%/{printf " %7.1f", $NF}
         /^all targets/{printf " %7.3f", $NF}' "${out}/table_${row}.txt"
    echo
  done
  echo "(percent correct; the paper's largest gain is in the 50-60% bin;"
  echo " AR: BOP 2019's average recall of VSD, MSSD and MSPD, docs/bop19.md)"
} | tee "${out}/table.txt"
echo "paper_experiment.sh: done in $(( $(date +%s) - start )) s; ${out}/table.txt"
