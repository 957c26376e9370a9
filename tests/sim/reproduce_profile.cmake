# `reproduce --profile official` on Driver's Figure 3 (--quick): the published code's behaviours,
# each visible in what the program writes — DPB's cells are fingerprinted with the random first
# batch and the unit θ̂, Max Regret's with the published objective, the abrupt schedule is the
# published one (400 rounds scaled by 0.2 = 80, two small jumps), and the report names the
# profile and shows the linear regret as m_CR. Then one flag overrides the profile ("custom").
# Usage: cmake -DREPRODUCE=<path> -DWORK=<dir> -P reproduce_profile.cmake
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(args --quick --figure 3 --env driver --algorithms DPB,MaxRegret --seeds 2 --threads 2 --no-progress --no-plots
    --cache "${WORK}/cache")
execute_process(COMMAND "${REPRODUCE}" ${args} --profile official --out "${WORK}/official"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "reproduce --profile official failed (${rc}):\n${out}\n${err}")
endif()

set(cells "${WORK}/official/figure3/driver/cells")
file(STRINGS "${cells}/DPB-seed0.csv" dpb_lines)
list(GET dpb_lines 1 fingerprint)
foreach(word "first_batch=random" "normalise_theta" "scenario=abrupt/official")
  string(FIND "${fingerprint}" "${word}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "DPB's cell fingerprint lacks '${word}': ${fingerprint}")
  endif()
endforeach()
file(STRINGS "${cells}/MaxRegret-seed0.csv" regret_lines)
list(GET regret_lines 1 regret_fingerprint)
string(FIND "${regret_fingerprint}" "objective=published_ratio" at)
if(at EQUAL -1)
  message(FATAL_ERROR "Max Regret's cell fingerprint lacks the published objective: ${regret_fingerprint}")
endif()
# 3 header lines, 80 rounds, the end line.
list(LENGTH dpb_lines n)
if(NOT n EQUAL 84)
  message(FATAL_ERROR "DPB's cell has ${n} lines, expected 84 (80 rounds of the published schedule scaled by 0.2)")
endif()
# The first batch is random: the linear regret of round 1 is positive and the cosine of round 1
# is that of a learner told 10 random queries (nothing more to check without the draw itself);
# the jumps of the published schedule are small: below 0.6 on average, against 1.267 and 1.775.
if(NOT err MATCHES "figure3/driver: realised ‖Δθ\\*‖ \\(mean over seeds\\): ([0-9.]+) ([0-9.]+)")
  message(FATAL_ERROR "no realised jumps on stderr:\n${err}")
endif()
foreach(jump "${CMAKE_MATCH_1}" "${CMAKE_MATCH_2}")
  if(jump GREATER_EQUAL 0.6 OR jump LESS_EQUAL 0)
    message(FATAL_ERROR "a jump of the published abrupt schedule is ${jump}, expected in (0, 0.6)")
  endif()
endforeach()
file(READ "${WORK}/official/REPORT.md" report)
foreach(text "| profile | official:" "m_CR of the linear regret" "Figure 3 the published schedule"
             "Max Regret R(m,n) + R(n,m)")
  string(FIND "${report}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "REPORT.md lacks '${text}'")
  endif()
endforeach()

# One flag against the profile: the published code's settings but the regret of eq. (6).
execute_process(COMMAND "${REPRODUCE}" ${args} --profile official --regret eq6 --out "${WORK}/custom"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "reproduce --profile official --regret eq6 failed (${rc}):\n${out}\n${err}")
endif()
file(READ "${WORK}/custom/REPORT.md" report)
foreach(text "| profile | custom:" "m_CR of eq. (6)")
  string(FIND "${report}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the custom run's REPORT.md lacks '${text}'")
  endif()
endforeach()
# The cells do not depend on which regret is shown: the custom run computed the same cells again
# into its own directory, with the same numbers.
file(SHA256 "${WORK}/official/figure3/driver/cells/DPB-seed1.csv" a)
file(SHA256 "${WORK}/custom/figure3/driver/cells/DPB-seed1.csv" b)
if(NOT a STREQUAL b)
  message(FATAL_ERROR "the same cell differs between the official and the custom run")
endif()
file(REMOVE_RECURSE "${WORK}")
