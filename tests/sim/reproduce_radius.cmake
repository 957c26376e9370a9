# `reproduce --radius theorem1|design|constant` on Driver's Figure 3 (--quick, DPB): each radius is
# in DPB's cell fingerprint and the report, design runs at full width unless --alpha-scale says
# otherwise, the default results directory names the radius, the radii's results differ, and the
# combinations that make no sense are refused before any work.
# Usage: cmake -DREPRODUCE=<path> -DWORK=<dir> -P reproduce_radius.cmake
cmake_policy(SET CMP0057 NEW)  # if(IN_LIST)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(args --quick --figure 3 --env driver --algorithms DPB --seeds 2 --threads 2 --no-progress --no-plots
    --cache "${WORK}/cache")

# refused(<regex the message must match> <arguments...>)
function(refused pattern)
  execute_process(COMMAND "${REPRODUCE}" ${args} ${ARGN} --out "${WORK}/refused"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "accepted: ${ARGN}\n${out}\n${err}")
  endif()
  if(NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "the message for ${ARGN} is\n  ${err}\nwhich does not match\n  ${pattern}")
  endif()
  if(EXISTS "${WORK}/refused")
    message(FATAL_ERROR "a refused run wrote ${WORK}/refused: ${ARGN}")
  endif()
endfunction()
refused("--radius constant needs --alpha" --radius constant)
refused("--alpha = 0\\.300000 needs --radius constant \\(radius is design\\)" --radius design --alpha 0.3)
refused("--alpha-scale scales --radius theorem1 or design, not constant" --radius constant --alpha 0.3 --alpha-scale 0.5)
refused("--alpha = -1\\.000000 must be finite and >= 0" --radius constant --alpha -1)
refused("--radius: .*bogus.* not in \\{theorem1,design,constant\\}" --radius bogus)
refused("--pool-constants takes D and c_mu from the pool; drop --D and --c-mu" --radius design --pool-constants --D 2)

# run(<name> <REPORT.md text> <fingerprint text> <arguments...>): runs in ${WORK} with the default
# results directory, which must be results/<name>.
function(run name report_text fingerprint_text)
  execute_process(COMMAND "${REPRODUCE}" ${args} ${ARGN} WORKING_DIRECTORY "${WORK}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "reproduce ${ARGN} failed (${rc}):\n${out}\n${err}")
  endif()
  set(dir "${WORK}/results/${name}")
  if(NOT EXISTS "${dir}/REPORT.md")
    message(FATAL_ERROR "reproduce ${ARGN} did not write ${dir}/REPORT.md")
  endif()
  file(READ "${dir}/REPORT.md" report)
  string(FIND "${report}" "${report_text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${dir}/REPORT.md lacks '${report_text}'")
  endif()
  file(STRINGS "${dir}/figure3/driver/cells/DPB-seed0.csv" lines)
  list(GET lines 1 fingerprint)
  string(FIND "${fingerprint}" "${fingerprint_text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "DPB's cell fingerprint lacks '${fingerprint_text}': ${fingerprint}")
  endif()
endfunction()
run(quick "width 0.5·α_t (Theorem 1)" "radius=theorem1 alpha_scale=0.5")
run(quick-design "width 1·α★_t (dpb::design_radius" "radius=design alpha_scale=1" --radius design)
run(quick-constant "width α = 0.3 in every round (constant)" "radius=constant alpha=0.29999999999999999" --radius constant --alpha 0.3)
run(quick-design-pool "D = the pool's largest ‖X‖, c_μ = μ̇(S·D) (--pool-constants)" "D=pool c_mu=pool radius=design"
    --radius design --pool-constants)
execute_process(COMMAND "${REPRODUCE}" ${args} --radius design --alpha-scale 0.5 --out "${WORK}/design-half"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "reproduce --radius design --alpha-scale 0.5 failed (${rc}):\n${out}\n${err}")
endif()
file(READ "${WORK}/design-half/REPORT.md" report)
string(FIND "${report}" "width 0.5·α★_t" at)
if(at EQUAL -1)
  message(FATAL_ERROR "--alpha-scale 0.5 with --radius design is not in the report")
endif()
# Different widths choose different queries: the DPB summaries differ pairwise.
set(summaries "${WORK}/results/quick/figure3/driver/summary.csv" "${WORK}/results/quick-design/figure3/driver/summary.csv"
              "${WORK}/results/quick-constant/figure3/driver/summary.csv" "${WORK}/design-half/figure3/driver/summary.csv"
              "${WORK}/results/quick-design-pool/figure3/driver/summary.csv")
set(hashes "")
foreach(f ${summaries})
  file(SHA256 "${f}" h)
  if(h IN_LIST hashes)
    message(FATAL_ERROR "${f} equals the summary of another radius")
  endif()
  list(APPEND hashes "${h}")
endforeach()
# A sweep over the radius: its cells are the reproduction's, byte for byte.
file(WRITE "${WORK}/radius.json" "{\"name\": \"radius\", \"base\": \"quick\", \"seeds\": 2,
  \"fixed\": {\"scenario\": \"abrupt\", \"env\": \"driver\", \"algorithm\": \"DPB\", \"alpha\": 0.3},
  \"grid\": {\"radius\": [\"theorem1\", \"design\", \"constant\"]}}")
execute_process(COMMAND "${REPRODUCE}" --sweep "${WORK}/radius.json" --cache "${WORK}/cache" --no-progress --no-plots
                        --threads 2 --out "${WORK}/sweep"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the radius sweep failed (${rc}):\n${out}\n${err}")
endif()
foreach(pair "theorem1|quick" "design|quick-design" "constant|quick-constant")
  string(REPLACE "|" ";" pair "${pair}")
  list(GET pair 0 radius)
  list(GET pair 1 dir)
  file(GLOB mine "${WORK}/sweep/cells/abrupt/driver/cells/DPB*radius=${radius}*-seed1.csv")
  list(LENGTH mine found)
  if(NOT found EQUAL 1)
    message(FATAL_ERROR "the sweep has ${found} cells of radius ${radius} for seed 1: ${mine}")
  endif()
  file(SHA256 "${mine}" a)
  file(SHA256 "${WORK}/results/${dir}/figure3/driver/cells/DPB-seed1.csv" b)
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "the sweep's ${mine} differs from the reproduction's results/${dir} cell")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK}")
