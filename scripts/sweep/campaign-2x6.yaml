# The campaign of the sweep tests (scripts/sweep/test-parallel.sh,
# scripts/slurm/test-slurm.sh): 2 scenarios x 6 seeds, oracle, a few seconds a run.
scenarios: [indoor-test2, wall-pi]
seeds: 1-6
perception: oracle
pose: mocap
