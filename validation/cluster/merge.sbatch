#!/bin/bash
# The merge of a sharded sweep (see sweep.sbatch, whose settings it uses): runs no task,
# writes the merged files into OUT, or fails naming the missing tasks and shard indices.
#   sbatch --dependency=afterok:$ARRAY_JOB_ID merge.sbatch
# from the directory holding sweep.sbatch (or set SWEEP_SBATCH=/path/to/sweep.sbatch); or, on
# a login node: attrition dem sweep <the same flags> --shard merge --out OUT
#SBATCH --job-name=attrition-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=1:00:00
#SBATCH --output=slurm-%x-%j.out
SHARD=merge exec bash "${SWEEP_SBATCH:-${SLURM_SUBMIT_DIR:-.}/sweep.sbatch}"
