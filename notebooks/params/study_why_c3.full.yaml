# Full-size explanation study "Why C3 does not win" (declared in data/paper/why_c3.json
# before any of its runs): the verdicts' 20 odometry-noise members, the pairs C3-C1, C2-C1
# and C3-C6, the three circles, and every counterfactual including the physics robot
# (plant mujoco, the physics reading's nominal cell; C4 and C5 run there on the sinusoid
# too). The re-tuned gains come from the committed full-size MCE grid
# (data/results/full/map_mce_grid). Computed into data/results/full/study_why_c3/ by
#   python -m wmrcore.pipeline.full --only study_why_c3
ensemble: 20
controllers: ["C1", "C2", "C3", "C6"]
plants: ["kinematic", "mobilesim", "pioneer", "mujoco"]
radii: [1.5, 2.5, 3.5]
