# The cluster layer: the Slurm commands (sbatch, squeue, scontrol, scancel) run and read, the batch script a
# job runs as on a node, and what a task's exit record says. The server's Slurm executor stands on it.
add_library(cubepack_cluster
  src/batch_script.cpp
  src/process_runner.cpp
  src/slurm_client.cpp
  src/task_outcome.cpp
)
target_include_directories(cubepack_cluster PUBLIC include PRIVATE src)
target_link_libraries(cubepack_cluster PUBLIC cubepack_jobs)
