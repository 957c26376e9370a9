# Sweep files the program must refuse, each with a message naming the setting and what it allows,
# before any work is done.
# Usage: cmake -DREPRODUCE=<path> -DWORK=<dir> -P sweep_errors.cmake
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(ok_fixed "\"fixed\": {\"scenario\": \"smooth\", \"env\": \"driver\"}")
set(n 0)
# refused(<file text> <regex the message must match> [extra arguments...])
function(refused text pattern)
  math(EXPR k "${n} + 1")
  set(n ${k} PARENT_SCOPE)
  set(f "${WORK}/bad${k}.json")
  file(WRITE "${f}" "${text}")
  execute_process(COMMAND "${REPRODUCE}" --sweep "${f}" ${ARGN} --out "${WORK}/out" --cache "${WORK}/cache" --no-progress
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "accepted: ${text}\n${out}\n${err}")
  endif()
  if(NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "the message for\n  ${text}\nis\n  ${err}\nwhich does not match\n  ${pattern}")
  endif()
  if(EXISTS "${WORK}/out")
    message(FATAL_ERROR "a refused sweep wrote ${WORK}/out: ${text}")
  endif()
endfunction()

refused("{${ok_fixed}, \"grid\": {\"gama\": [0.9]}}"
        "unknown setting grid\\.gama; allowed: profile, figure, scenario, env, algorithm, gamma, radius, alpha_scale, alpha, lambda")
refused("{${ok_fixed}, \"grid\": {}}" "grid is empty; a sweep needs at least one setting with a list of values")
refused("{${ok_fixed}}" "grid is empty")
refused("{${ok_fixed}, \"grid\": {\"gamma\": []}}" "grid\\.gamma = \\[\\] must be a non-empty list of values")
refused("{${ok_fixed}, \"grid\": {\"gamma\": 0.9}}" "grid\\.gamma = 0\\.9 must be a non-empty list of values")
refused("{${ok_fixed}, \"grid\": {\"gamma\": [0.9, 1.5]}}" "grid\\.gamma = 1\\.5 is not allowed; allowed: a number in \\(0, 1\\)")
refused("{${ok_fixed}, \"grid\": {\"gamma\": [0.9, \"0.95\"]}}" "grid\\.gamma = \"0\\.95\" is not allowed; allowed: a number in \\(0, 1\\)")
refused("{${ok_fixed}, \"grid\": {\"gamma\": [0.9, 0.9]}}" "grid\\.gamma lists 0\\.9 twice")
refused("{${ok_fixed}, \"grid\": {\"lambda\": [-1]}}" "grid\\.lambda = -1 is not allowed; allowed: a number > 0")
refused("{${ok_fixed}, \"grid\": {\"radius\": [\"design\", \"wide\"]}}"
        "grid\\.radius = \"wide\" is not allowed; allowed: theorem1, design or constant")
refused("{${ok_fixed}, \"grid\": {\"radius\": [\"design\", \"constant\"]}}"
        "radius constant needs alpha \\(its width in every round\\), in fixed or grid")
refused("{${ok_fixed}, \"grid\": {\"alpha\": [0.5, -1]}}" "grid\\.alpha = -1 is not allowed; allowed: a number >= 0")
refused("{${ok_fixed}, \"grid\": {\"batch\": [10, 2.5]}}" "grid\\.batch = 2\\.5 is not allowed; allowed: an integer >= 1")
refused("{${ok_fixed}, \"grid\": {\"trajectories\": [201]}}" "grid\\.trajectories = 201 is not allowed; allowed: an even integer >= 2")
refused("{${ok_fixed}, \"grid\": {\"algorithm\": [\"DPB\", \"Oracle\"]}}"
        "grid\\.algorithm = \"Oracle\" is not allowed; allowed: DPB, Greedy, Medoid, DPP, Information, MaxRegret, Random")
refused("{\"fixed\": {\"scenario\": \"smooth\", \"env\": \"moon\"}, \"grid\": {\"gamma\": [0.9]}}"
        "fixed\\.env = \"moon\" is not allowed; allowed: driver")
refused("{\"fixed\": {\"scenario\": \"sudden\", \"env\": \"driver\"}, \"grid\": {\"gamma\": [0.9]}}"
        "fixed\\.scenario = \"sudden\" is not allowed; allowed: smooth, abrupt or static")
refused("{\"fixed\": {\"figure\": 5}, \"grid\": {\"gamma\": [0.9]}}" "fixed\\.figure = 5 is not allowed; allowed: 2, 3 or 4")
refused("{\"fixed\": {\"figure\": 2, \"env\": \"driver\"}, \"grid\": {\"gamma\": [0.9]}}"
        "figure cannot be combined with scenario or env")
refused("{\"grid\": {\"gamma\": [0.9]}}" "no experiment; set figure \\(2, 3, 4\\) or scenario")
refused("{\"fixed\": {\"scenario\": \"smooth\"}, \"grid\": {\"gamma\": [0.9]}}" "scenario needs env; allowed: driver")
refused("{${ok_fixed}, \"grid\": {\"gamma\": [0.9]}, \"seeds\": 0}" "seeds = 0 is not allowed; allowed: a count >= 1 or a list")
refused("{${ok_fixed}, \"grid\": {\"gamma\": [0.9]}, \"seeds\": [1, 1]}" "seeds = \\[1,1\\] is not allowed")
refused("{${ok_fixed}, \"grid\": {\"gamma\": [0.9]}, \"seed\": 3}"
        "unknown key \"seed\"; allowed: name, description, base, seeds, reference, fixed, grid")
refused("{${ok_fixed}, \"grid\": {\"gamma\": [0.9]}, \"base\": \"fast\"}" "base = \"fast\" is not allowed; allowed: paper, quick")
refused("{${ok_fixed}, \"grid\": {\"gamma\": [0.9]}, \"name\": \"a/b\"}" "name = \"a/b\" must be letters, digits")
refused("{${ok_fixed}, \"grid\": {\"algorithm\": [\"DPB\", \"Greedy\"]}, \"reference\": \"Medoid\"}"
        "reference = \"Medoid\" is not allowed; allowed: an algorithm of the sweep")
refused("{\"fixed\": {\"scenario\": \"smooth\", \"env\": \"driver\", \"gamma\": 0.9}, \"grid\": {\"gamma\": [0.9]}}"
        "gamma is both in grid and in fixed")
refused("{${ok_fixed}, \"grid\": {\"regret\": [\"eq6\", \"linear\"]}}" "regret cannot be swept: it only chooses the m_CR")
refused("{${ok_fixed}, \"grid\": {\"gamma\": [0.9]}" "is not valid JSON")
refused("{${ok_fixed}, \"grid\": {\"gamma\": [0.9]}}" "--gamma cannot be combined with --sweep" --gamma 0.9)
refused("{${ok_fixed}, \"grid\": {\"gamma\": [0.9]}}" "--dry-run needs --slurm" --dry-run)
file(REMOVE_RECURSE "${WORK}")
