# `reproduce --pool-file driver=FILE` on an .npz in the published code's layout (an array
# "features" of shape (N, d), paired i against i + N/2), written here with NumPy: the run uses
# exactly that set (its cells name the file), and a file of the wrong dimension is refused with a
# message naming it.
# Usage: cmake -DREPRODUCE=<path> -DPYTHON=<python with numpy> -DWORK=<dir> -P reproduce_pool_file.cmake
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
execute_process(
  COMMAND "${PYTHON}" -c "import numpy as np, sys\nrng = np.random.default_rng(3)\nnp.savez(sys.argv[1], features=rng.uniform(0, 1, size=(600, 4)))\nnp.savez_compressed(sys.argv[2], features=rng.uniform(0, 1, size=(600, 3)))"
          "${WORK}/pool.npz" "${WORK}/three.npz"
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "writing the pool files failed:\n${err}")
endif()
set(args --quick --figure 3 --env driver --algorithms DPB --seeds 1 --threads 2 --no-progress --no-plots
    --cache "${WORK}/cache" --out "${WORK}/results")
execute_process(COMMAND "${REPRODUCE}" ${args} --pool-file "driver=${WORK}/pool.npz"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "reproduce --pool-file failed (${rc}):\n${out}\n${err}")
endif()
if(NOT err MATCHES "pool driver: 600 trajectories, K = 300")
  message(FATAL_ERROR "the run did not report the file's pool:\n${err}")
endif()
file(STRINGS "${WORK}/results/figure3/driver/cells/DPB-seed0.csv" lines)
list(GET lines 1 fingerprint)
if(NOT fingerprint MATCHES "set=file:pool.npz-[0-9a-f]+-features ")
  message(FATAL_ERROR "the cell does not name the pool file: ${fingerprint}")
endif()
execute_process(COMMAND "${REPRODUCE}" ${args} --pool-file "driver=${WORK}/three.npz"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "a pool of dimension 3 for Driver was accepted")
endif()
if(NOT err MATCHES "three.npz")
  message(FATAL_ERROR "the refusal does not name the file:\n${err}")
endif()
file(REMOVE_RECURSE "${WORK}")
