#!/ usr / bin / env bash
#The experiment of Krull et al.2015, Sec.4(Fig.4 - 5), scaled to a CPU:
# 1. generate occluded scenes of LINEMOD objects 15 and 4 and LM - O - like
#occlusion test scenes of the 8 LM - O objects(posesynth_generate);
# 2. train a forest for 4 and 15 and one for the LM - O objects
#(posesynth_train_forest; the paper, too, used different forests for
#training and testing);
# 3. train the CNN energy on object 15, validated on object 4
#(posesynth_train_cnn, maximum likelihood, Sec.3.4);
# 4. estimate the test poses with the same forest and hypotheses, energy
#brachmann versus cnn(posesynth_estimate), and evaluate both per object
#and by occlusion bin(posesynth_eval).
#Sizes come from configs / small.flags(SCALE = small, CI - sized, plumbing
#only), configs / demo.flags(SCALE = demo : the demo's sizes, tens of minutes
#on 2 cores) or configs / paper.flags(SCALE = paper).Output:
#${OUT : -experiment } /.
set - euo pipefail cd "$(dirname " $0 ")/.." scale = "${SCALE:-small}" flags =
    "configs/${scale}.flags"
#The training tables of the forests and the CNN : as many as the test's,
#except at the demo's size, whose test split is small (as scripts/demo.sh).
    train_tables = () if[["${scale}" == demo]]; then
  train_tables=(--synth_num_scenes=60 --synth_images_per_scene=8)
fi
out="${OUT:-experiment}"
bin="${POSESYNTH_BUILD_DIR:-build}"
mkdir -p "${out}"
for program in posesynth_generate posesynth_train_forest posesynth_train_cnn \
               posesynth_estimate posesynth_eval;
do
  if
    [[!-x "${bin}/${program}"]]; then
    echo "paper_experiment.sh: ${bin}/${program} missing; run scripts/build.sh" >&2
    exit 1
  fi
done
start=$(date +%s)

#The CNN's side (Sec. 4.2): a forest for objects 4 and 15, and occluded
#scenes of both(split "occluded") for the CNN's training (object 15) and
#validation(object 4).Forests train on cluttered tables like the scenes
#they are used on(split "train", other seeds) : better than on views of
#each object alone(README, "The forest").
"${bin}/posesynth_generate" --flagfile="${flags}" --synth_split=test \
    --synth_split_name=train --synth_models_root=data/lm_extra \
    --synth_obj_ids=4,15 --synth_distractor_roots=data/lmo \
    --synth_seed=5 "${train_tables[@]}" --synth_output_dir="${out}/lm_extra"
"${bin}/posesynth_generate" --flagfile="${flags}" --synth_split=test \
    --synth_split_name=occluded --synth_models_root=data/lm_extra \
    --synth_obj_ids=4,15 --synth_distractor_roots=data/lmo \
    --synth_seed=2 "${train_tables[@]}" --synth_output_dir="${out}/lm_extra"
"${bin}/posesynth_train_forest" --flagfile="${flags}" \
    --forest_dataset="${out}/lm_extra" --forest_obj_ids=4,15 \
    --forest_eval_split=occluded --forest_output="${out}/forest_lm_extra.bin"
"${bin}/posesynth_train_cnn" --flagfile="${flags}" \
    --cnn_train_dataset="${out}/lm_extra" --cnn_train_split=occluded \
    --cnn_train_obj_ids=15 --cnn_val_dataset="${out}/lm_extra" \
    --cnn_val_split=occluded --cnn_val_obj_ids=4 \
    --cnn_forest="${out}/forest_lm_extra.bin" --cnn_output_dir="${out}/cnn"

#The test side(Sec.4.3, as the paper : another forest for testing) : the 8
#LM - O objects, LM - O - like occlusion, one forest and the same hypotheses
#(same seed) for both energies.
"${bin}/posesynth_generate" --flagfile="${flags}" --synth_split=test \
    --synth_split_name=train --synth_models_root=data/lmo --synth_seed=3 \
    "${train_tables[@]}" --synth_output_dir="${out}/lmo"
"${bin}/posesynth_generate" --flagfile="${flags}" --synth_split=test \
    --synth_models_root=data/lmo --synth_occlusion_level=1.0 --synth_seed=4 \
    --synth_output_dir="${out}/lmo"
"${bin}/posesynth_train_forest" --flagfile="${flags}" \
    --forest_dataset="${out}/lmo" --forest_output="${out}/forest_lmo.bin"

for energy in brachmann cnn;
do
"${bin}/posesynth_estimate" --flagfile = "${flags}" --dataset =
    "${out}/lmo" --split = test-- forest = "${out}/forest_lmo.bin" --energy =
        "${energy}" --cnn_weights = "${out}/cnn/cnn_weights.pscnn" --seed =
            1 --output =
                "${out}/results_${energy}.csv"
                "${bin}/posesynth_eval" --dataset = "${out}/lmo" --split =
                    test-- results = "${out}/results_${energy}.csv" --out =
                        "${out}/eval_${energy}" | tee
                        "${out}/table_${energy}.txt" done echo
                        "paper_experiment.sh: done in $(( $(date +%s) - start "
                        ")) s; tables in ${out}/table_*.txt"
